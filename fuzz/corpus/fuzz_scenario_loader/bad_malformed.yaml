{name: [unclosed
