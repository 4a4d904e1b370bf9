# The person moves things by hand; the physics decides where they end up.
# Runs with the foundation alone: move, wait and physical expectations.
scene: ../scenes/kitchen.yaml
steps:
  - expect: {on: [[cheezit, left table], [glass, right table]], holding: nothing}
  - move: {object: cheezit, to: zone 2}
  - wait: 1
  - expect: {in: [[cheezit, zone 2]], on: [[cheezit, right table]], not_in: [[cheezit, zone 1]]}
  - move: {object: sponge, to: dish area}
  - expect: {in: [[sponge, dish area]], on: [[sponge, dish area], [sponge, right table]]}
  - move: {object: mustard, to: bottom shelf}
  - move: {object: glass, to: top shelf}
  - wait: 2
  - expect: {on: [[mustard, bottom shelf], [glass, top shelf], [glass, shelf]]}
