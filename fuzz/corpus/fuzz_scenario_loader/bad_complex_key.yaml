? [complex, key]
: 1
