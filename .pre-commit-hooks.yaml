# Lets other repositories run `fingerlike check` on their network files as a
# pre-commit hook; restrict `files:` in your .pre-commit-config.yaml to where
# your networks live, e.g. `files: ^networks/.*\.ya?ml$`.
- id: fingerlike-check
  name: fingerlike check
  description: Check fingerlike network files (schema, names, expressions, graph, well-posedness, expect).
  entry: fingerlike check
  language: python
  types: [yaml]
