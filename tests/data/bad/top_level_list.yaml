# expect: {path}:3:1: error: the document must be a mapping, not a list
# the document is a list, not a mapping
- fingerlike: 1
- name: example1
