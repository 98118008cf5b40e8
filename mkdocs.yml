site_name: slipgait
site_description: The bipedal SLIP model of Martinez Salazar, Carbajal & Ivanenko — step maps, robust gaits, walk-run transitions
repo_name: slipgait
docs_dir: docs
site_dir: build/site
exclude_docs: |
  hooks/
hooks:
  - docs/hooks/example_notes.py
theme:
  name: material
  features:
    - navigation.sections
    - content.code.copy
extra:
  social:
    - icon: fontawesome/solid/book-open
      link: https://arxiv.org/abs/1403.0879
      name: "The paper: arXiv:1403.0879"
nav:
  - Home: index.md
  - Getting started: getting-started.md
  - The model and its conventions: model.md
  - User guide:
      - Overview, inputs and outputs: guide/index.md
      - Return maps: guide/maps.md
      - Regions: guide/regions.md
      - Symmetric gaits: guide/gaits.md
      - Transitions and hopping: guide/transitions.md
      - Monte Carlo robustness: guide/montecarlo.md
      - Sweeps and calibration: guide/sweeps.md
      - Recorded signals: guide/recordings.md
      - Reproducing the paper: guide/reproduction.md
      - "A second paper: Seyfarth 2003": guide/seyfarth.md
      - Dask: guide/dask.md
  - "Tutorial: robust walking at 840 J": tutorial.ipynb
  - "Claims of the paper beside ours": claims.md
  - "Gallery: which run made which figure": gallery.md
  - Numerics and performance: numerics.md
  - Development: development.md
  - API reference:
      - Parameters and the section S: api/params.md
      - The step map: api/step.md
      - The apex map of running: api/apex.md
      - Return maps and regions: api/maps.md
      - Gaits and observables: api/gaits.md
      - Transitions and hopping: api/transitions.md
      - Signal analysis: api/analysis.md
      - Figures: api/figures.md
      - Reproducing the paper: api/report.md
plugins:
  - search
  - mkdocs-jupyter:
      execute: true
      allow_errors: false
      include_source: true
  - mkdocstrings:
      handlers:
        python:
          paths: [src]
          options:
            docstring_style: numpy
            show_root_heading: true
            show_source: false
            members_order: source
            show_category_heading: true
            filters: ["!^_"]
markdown_extensions:
  - admonition
  - tables
  - toc:
      permalink: true
  - pymdownx.highlight
  - pymdownx.inlinehilite
  - pymdownx.superfences
  - pymdownx.arithmatex:
      generic: true
extra_javascript:
  - assets/katex/katex.min.js
  - assets/katex/auto-render.min.js
  - assets/javascripts/katex.js
extra_css:
  - assets/katex/katex.min.css
