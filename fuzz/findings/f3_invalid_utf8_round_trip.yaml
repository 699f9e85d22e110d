name: turn_in_pÃ(lace
duration: 2.0
