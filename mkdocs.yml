# The documentation site: `pip install ".[docs]" && mkdocs build --strict` (site/), `mkdocs serve` to browse.
site_name: railhopf
site_description: Railway vehicle hunting stability, open and scriptable
docs_dir: docs
site_dir: site
strict: true
hooks:
  - docs/hooks/commands.py
theme:
  name: material
  features: [navigation.sections, navigation.top, search.highlight, content.code.copy]
plugins:
  - search
  - mkdocs-jupyter:
      execute: false
      include: ["notebooks/*.ipynb"]
      include_source: true
  - mkdocstrings:
      default_handler: python
      handlers:
        python:
          paths: [src]
          options:
            docstring_style: numpy
            show_source: false
            show_root_heading: true
            members_order: source
            filters: ["!^_"]
            show_if_no_docstring: false
            heading_level: 2
markdown_extensions:
  - admonition
  - tables
  - toc:
      permalink: true
  - pymdownx.highlight
  - pymdownx.superfences
  - pymdownx.snippets:
      base_path: ["."]
      check_paths: true
nav:
  - Home (the README tour): index.md
  - Commands:
      - Commands and JSON: cli.md
      - railhopf models: commands/models.md
      - railhopf critical: commands/critical.md
      - railhopf normal-form: commands/normal-form.md
      - railhopf simulate: commands/simulate.md
      - railhopf montecarlo: commands/montecarlo.md
      - railhopf ramp: commands/ramp.md
      - railhopf ramp-continuous: commands/ramp-continuous.md
      - railhopf contact: commands/contact.md
      - railhopf conicity: commands/conicity.md
      - railhopf compare: commands/compare.md
      - railhopf track: commands/track.md
      - railhopf profile: commands/profile.md
      - railhopf continue: commands/continue.md
      - railhopf sensitivity: commands/sensitivity.md
      - railhopf response: commands/response.md
      - railhopf creep: commands/creep.md
      - railhopf vehicle: commands/vehicle.md
      - railhopf joint: commands/joint.md
      - railhopf report: commands/report.md
      - railhopf wheelset-forces: commands/wheelset-forces.md
  - Guides:
      - Stability report: report.md
      - Speed ramps: ramp.md
      - Periodic orbits: continuation.md
      - Integrators: integrators.md
      - Contact geometry: contact.md
      - Creep laws: creep.md
      - Vehicles as data: vehicles.md
      - Track irregularities: track.md
      - Running indices: indices.md
      - Scaling out: scaling.md
      - Performance: performance.md
  - Models:
      - srt6: models/srt6.md
      - rigid-bogie: models/rigid-bogie.md
      - cooperrider: models/cooperrider.md
      - car17: models/car17.md
      - car50: models/car50.md
      - wheelset: models/wheelset.md
      - wheelset-vertical: models/wheelset-vertical.md
  - Python API:
      - Overview: api.md
      - railhopf.analysis: reference/analysis.md
      - railhopf.indices: reference/indices.md
      - Problem and contact sources: reference/problem.md
  - Gallery: gallery.md
  - Notebooks:
      - From the Hopf point to the fold: notebooks/bogie_hopf_to_fold.ipynb
      - Monte Carlo of the nonlinear critical speed: notebooks/montecarlo_nonlinear.ipynb
  - Plugin guide: plugins.md
  - Architecture: architecture.md
  - Contributing: contributing.md
