site_name: gaitrs
site_description: Joint-angle curves and gait identity from side-view video of a person walking, on a CPU.
docs_dir: docs
theme:
  name: material
  features:
    - navigation.sections
    - content.code.copy
nav:
  - Home: index.md
  - Getting started: getting-started.md
  - The command line: cli.md
  - Outputs and the contract: outputs.md
  - Python API: api.md
  - Method and decisions: manual.md
  - Accuracy: accuracy.md
  - Speed: speed.md
  - Gait recognition: recognition.md
  - Segmentation: segmentation.md
  - Development: development.md
hooks:
  - docs/hooks.py
plugins:
  - search
  - mkdocstrings:
      handlers:
        python:
          paths: [python]
          options:
            docstring_style: google
            show_source: false
            show_root_heading: true
            heading_level: 3
markdown_extensions:
  - tables
  - admonition
  - toc:
      permalink: true
exclude_docs: |
  *.py
