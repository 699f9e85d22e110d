name: nul
duration: "\u0000"
