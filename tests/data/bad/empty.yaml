# expect: {path}:1:1: error: the file is empty: expected a mapping with `fingerlike: 1`
# a file with nothing but comments is empty
