rod: {length: 100, EI: 10, EA: 1.0e7, weight: 100}
ends:
  start: {position: [0, 0, 0]}
  end: {position: [80, 0, 0]}
