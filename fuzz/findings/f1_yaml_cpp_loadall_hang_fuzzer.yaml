, key]
: 1
