# pre-commit hooks of ggstab (https://pre-commit.com). In a project's
# .pre-commit-config.yaml:
#
#   - repo: https://github.com/OWNER/ggstab
#     rev: vX.Y.Z
#     hooks:
#       - id: ggstab-check
#         # optional: options go in entry, before its "--"
#         entry: ggstab check --only-spacecraft --brief --min-margin 0.05 --
#
# pre-commit hands the hook every changed *.toml file; --only-spacecraft skips those
# without a [spacecraft] table (pyproject.toml, sweep specs), so only spacecraft
# configs are checked. --brief prints a line per file (FILE: verdict, margin) and the
# full report only of a file that fails. pre-commit appends the hook's args and then the file names to
# the entry, so the entry ends with "--": every file name is a file name, never an
# option (a file named --output=x.toml must not write x.toml). Options in args would
# come after the "--" and be refused as missing files: put them in entry. Exit 1 (an unstable or critical body, a margin below
# --min-margin) or 2 (a config that cannot be read) fails the commit.
- id: ggstab-check
  name: ggstab check (gravity-gradient stability)
  description: Check the gravity-gradient stability of changed spacecraft configs.
  entry: ggstab check --only-spacecraft --brief --
  language: python
  types: [toml]
  minimum_pre_commit_version: "3.0.0"
