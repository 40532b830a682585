# The documentation site: pip install -e '.[docs]' && mkdocs build --strict (or mkdocs serve).
# .ci/run builds it in strict mode: a broken link, a missing reference or a docstring warning
# fails the build.
site_name: eosma
site_description: Inverse kinematics of redundant robot arms with EOSMA and other metaheuristics
docs_dir: docs
site_dir: site
strict: true
repo_url: null
exclude_docs: |
  _hooks/
  results/**/*.json
  results/strong-baselines/run.sh
  results/strong-baselines/specs/
not_in_nav: |
  results/**
theme:
  name: material
  features:
    - navigation.sections
    - navigation.top
    - content.code.copy
    - search.highlight
hooks:
  - docs/_hooks/site.py
markdown_extensions:
  - admonition
  - attr_list
  - md_in_html
  - tables
  - toc:
      permalink: true
  - pymdownx.superfences
  - pymdownx.highlight
  - pymdownx.inlinehilite
plugins:
  - search
  - mkdocstrings:
      default_handler: python
      handlers:
        python:
          paths: [src]
          options:
            docstring_style: null
            extensions:
              - docs/_hooks/griffe_roles.py
            show_root_heading: true
            show_root_full_path: true
            show_source: false
            show_signature_annotations: true
            separate_signature: true
            heading_level: 2
            members_order: source
            filters: ["!^_"]
            merge_init_into_class: true
validation:
  nav:
    omitted_files: warn
    not_found: warn
    absolute_links: warn
  links:
    not_found: warn
    anchors: warn
    absolute_links: warn
    unrecognized_links: warn
nav:
  - Home: index.md
  - Guide:
      - Getting started: guide/getting-started.md
      - Poses and conventions: guide/poses.md
      - Methods and how to choose: guide/methods.md
      - Batches and paths: guide/batches-paths.md
      - Goals: guide/goals.md
      - Collisions: guide/collisions.md
      - The viewer: guide/viewer.md
      - The paper's study: guide/paper-study.md
      - Studies on Dask: guide/dask.md
      - Reproducibility: guide/reproducibility.md
      - Performance: guide/performance.md
      - Examples: guide/examples.md
      - Extending: extending.md
      - Parameters: parameters.md
  - Reference:
      - Python API:
          - eosma: api/eosma.md
          - eosma.ik: api/ik.md
          - eosma.goals: api/goals.md
          - eosma.view: api/view.md
          - Kinematics: api/kinematics.md
          - Collisions: api/collision.md
          - Optimizers: api/optim.md
      - Command line: cli.md
  - Changelog: changelog.md
