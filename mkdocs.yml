site_name: ggstab
site_description: Gravity-gradient attitude stability of spacecraft
docs_dir: docs
strict: true
# Not pages: the hooks, the scripts that draw the images, the benchmark recordings
# (the benchmarks page includes them through the hook).
exclude_docs: |
  hooks/
  scripts/
  benchmarks/
hooks:
  - docs/hooks/ggstab_docs.py
validation:
  links:
    absolute_links: warn
    anchors: warn
    unrecognized_links: warn

theme:
  name: material
  features:
    - content.code.copy
    - navigation.sections
    - navigation.top
    - search.highlight
    - toc.follow
  palette:
    - media: "(prefers-color-scheme: light)"
      scheme: default
      toggle:
        icon: material/weather-night
        name: Dark mode
    - media: "(prefers-color-scheme: dark)"
      scheme: slate
      toggle:
        icon: material/weather-sunny
        name: Light mode

plugins:
  - search
  - mkdocstrings:
      default_handler: python
      handlers:
        python:
          paths: [.]
          options:
            docstring_style: numpy
            show_source: false
            show_signature_annotations: true
            separate_signature: true
            signature_crossrefs: true
            show_root_heading: true
            show_root_full_path: false
            members_order: source
            merge_init_into_class: true
            show_if_no_docstring: false
            filters: ["!^_"]

markdown_extensions:
  - admonition
  - attr_list
  - md_in_html
  - tables
  - toc:
      permalink: true
  - pymdownx.details
  - pymdownx.superfences
  - pymdownx.highlight:
      anchor_linenums: true
  - pymdownx.inlinehilite
  - pymdownx.arithmatex:
      generic: true

nav:
  - Home: index.md
  - Tutorial: tutorial.md
  - Theory and conventions: theory.md
  - Pointing, capture and settling: pointing.md
  - Disturbances and the pointing budget: disturbances.md
  - Magnetic damping: magnetic.md
  - "Design: sizing a boom": design.md
  - Commands:
      - check: commands/check.md
      - map: commands/map.md
      - sweep: commands/sweep.md
      - simulate: commands/simulate.md
      - design: commands/design.md
  - Eccentric orbits: eccentric.md
  - Config and sweep spec files: config.md
  - Use in CI: ci.md
  - Clusters: clusters.md
  - Python API: api.md
  - Verification: verification.md
  - Benchmarks: benchmarks.md
  - Development: development.md
