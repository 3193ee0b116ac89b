obstacles: [{name: deep, polygon: [[[[[[[[[[0]]]]]]]]]]}]
