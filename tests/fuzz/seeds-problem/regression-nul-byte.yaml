crease: {s: [0, 1], reference: {kappa0: 0}, folded: {kappa: "1+s", tau: 0}}
tiles: {left: {boundary: [{line: {point: [0,1], direction: [1,0]}}, {polyline: {points: [[0,11],2,[]]}}]}, right: {boundary: {curve: {x: "u", y: "-1-u\0", u: [-1, 2]}}}}
