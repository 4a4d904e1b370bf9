# A breakfast counter: a tray, a mug and a bowl, fruit, a juice box and a sponge, three
# zones. Written for the unseen language corpus (mugs, bowls, trays, fruit, "the counter").
name: breakfast
robot: panda
user: {position: [1.2, 0.0]}
surfaces:
  - {name: counter, aliases: [kitchen counter, worktop], kind: table, center: [0.50, 0.0], size: [0.50, 0.90]}
  - {name: tray, kind: tray, center: [0.45, 0.30], size: [0.20, 0.20], top: 0.015}
zones:
  - {name: zone 1, on: counter, center: [0.40, -0.30], size: [0.14, 0.14, 0.25]}
  - {name: zone 2, on: counter, center: [0.64, -0.02], size: [0.14, 0.14, 0.25]}
  - {name: zone 3, on: counter, center: [0.65, 0.30], size: [0.14, 0.14, 0.25]}
objects:
  - {name: mug, aliases: [coffee mug, white mug], kind: cup, color: white, size: [0.07, 0.09], on: counter, at: [0.55, -0.15]}
  - {name: bowl, aliases: [cereal bowl], kind: cup, color: blue, size: [0.075, 0.05], on: counter, at: [0.38, 0.05]}
  - {name: apple, kind: cylinder, color: red, size: [0.07, 0.07], on: counter, at: [0.66, 0.12], categories: [fruit, food]}
  - {name: lemon, kind: cylinder, color: yellow, size: [0.06, 0.06], on: tray, at: [0.45, 0.30], categories: [fruit, food]}
  # A carton of juice, modelled as a bottle so that it can be poured from.
  - {name: juice box, aliases: [juice, juice carton], kind: bottle, color: orange, size: [0.055, 0.12], on: counter, at: [0.32, -0.08], categories: [drinks], contains: juice}
  - {name: sponge, kind: sponge, color: green, size: [0.07, 0.05, 0.03], on: counter, at: [0.30, 0.20]}
