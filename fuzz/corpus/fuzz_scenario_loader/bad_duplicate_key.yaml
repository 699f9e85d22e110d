name: dup
name: dup
duration: 1
