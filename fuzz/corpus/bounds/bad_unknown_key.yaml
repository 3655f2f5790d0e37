a.b: {max: 1, maxx: 2}
