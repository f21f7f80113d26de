# The simcontact manual: `make docs` builds it strictly into site/ (`make test` checks the build).
site_name: simcontact
site_description: Batch simulator of dynamic contact between deformable bodies
docs_dir: docs
strict: true
theme:
  name: material
  features:
    - navigation.sections
    - content.code.copy
markdown_extensions:
  - admonition
  - attr_list
  - tables
  - toc:
      permalink: true
  - pymdownx.highlight
  - pymdownx.superfences
nav:
  - Home: index.md
  - Getting started: getting-started.md
  - Writing a scenario: scenarios.md
  - Die motion and dies with mass: die-motion.md
  - Die shapes and side loads: die-shapes.md
  - Bodies of any shape (mapped grids): mapped-grids.md
  - Finite deformation (moving grid): finite-deformation.md
  - Axisymmetric bodies (r, z): axisymmetric.md
  - Scenario reference: reference/scenario.md
  - Materials: materials.md
  - Output format: output.md
  - Sweeps and clusters: sweeps.md
  - Postprocessing: postprocessing.md
  - Numerics and theory: theory.md
  - Verification: verification.md
  - Hertz impact (a sphere on a flat): hertz-impact.md
  - Machining study: machining-study.md
  - Accuracy and cost: accuracy.md
  - Benchmarks: benchmarks.md
  - Code layout: code-layout.md
  - Adding a stage kind: adding-a-stage.md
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
