"""Shared output plumbing: atomic and committed writes, row tables, safe text."""
