version: 1
name: [not, a, name]
