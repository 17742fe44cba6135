"""Gyrostat physics: a rigid bus with a constant-momentum wheel (and the rings' verdict)."""
