name: "arm€"
link_a: .nan
base: [.inf, 0]
joints: []
