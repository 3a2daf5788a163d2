rigflow: 1
name: empty
