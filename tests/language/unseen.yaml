# The `unseen` language corpus: 315 commands over examples/scenes/ (blocks, kitchen, twins,
# breakfast), written from situations by writers who never read the parser (the rules they
# followed are in unseen-conventions.md) and frozen before the compositional parser was built. The language
# benchmark and tests/language/test_unseen.py score it; never edit an expectation to match
# the parser's output without a `note:` beside it that says why.
#
# Conventions the writers followed, in short: spatial words are from the person's view (the
# person stands at x = 1.2 facing the robot; "left" = -y), "nearest to you" = nearest the
# robot; `on` for tables, boards, trays and objects, `in` for zones and areas; pick = holding;
# pour = pick the source, pour, put it back where it stood; wipe = pick the sponge, wipe; a
# goal inside a sequence of other actions is `[achieve, "on(a, b)"]`; a noun phrase (object
# or place) that fits several things is a clarify with the candidates; rule actions name the
# trigger's object, or `it` when the trigger does not name one object.

- category: stack
  scene: blocks
  text: "stack the green block on the blue one"
  expect: {type: goal, literals: [["on", green block, blue block]]}
- category: stack
  scene: blocks
  text: "could you put the yellow cube on top of the blue cube"
  expect: {type: goal, literals: [["on", yellow block, blue block]]}
- category: stack
  scene: blocks
  text: "hey fetch, put blue on green"
  expect: {type: goal, literals: [["on", blue block, green block]]}
- category: stack
  scene: blocks
  text: "stick the red brick on the yellow one"
  expect: {type: goal, literals: [["on", red block, yellow block]]}
- category: stack
  scene: blocks
  text: "hello baxter, can you stack the yellow block onto the green block please"
  expect: {type: goal, literals: [["on", yellow block, green block]]}
  note: "green currently sits on yellow; the goal is still on(yellow, green)"
- category: stack
  scene: twins
  text: "stack red block 1 on the yellow block"
  expect: {type: goal, literals: [["on", red block 1, yellow block]]}
- category: stack
  scene: twins
  text: "pop the small green block on top of the big green one"
  expect: {type: goal, literals: [["on", small green block, big green block]]}
- category: stack
  scene: twins
  text: "place the yellow block onto red block two"
  expect: {type: goal, literals: [["on", yellow block, red block 2]]}
- category: stack
  scene: twins
  text: "shift the big green block over onto the yellow one"
  expect: {type: goal, literals: [["on", big green block, yellow block]]}
- category: stack
  scene: breakfast
  text: "stack the bowl on top of the mug"
  expect: {type: goal, literals: [["on", bowl, mug]]}
- category: stack
  scene: kitchen
  text: "set the sponge on top of the cheezit box"
  expect: {type: goal, literals: [["on", sponge, cheezit]]}

# ---------------------------------------------------------------- place (11)
- category: place
  scene: kitchen
  text: "put the glass on the top shelf"
  expect: {type: goal, literals: [["on", glass, top shelf]]}
- category: place
  scene: kitchen
  text: "move the mustard over to the left table"
  expect: {type: goal, literals: [["on", mustard, left table]]}
- category: place
  scene: kitchen
  text: "pop the pringles onto the bottom shelf"
  expect: {type: goal, literals: [["on", pringles, bottom shelf]]}
- category: place
  scene: kitchen
  text: "chuck the sponge on the table on the right"
  expect: {type: goal, literals: [["on", sponge, right table]]}
  note: "sponge is already on the right table; 'table on the right' is the right table's alias"
- category: place
  scene: kitchen
  text: "lift the water bottle up onto the top shelf"
  expect: {type: goal, literals: [["on", bottle, top shelf]]}
- category: place
  scene: kitchen
  text: "I need you to put the glass on the table on the left"
  expect: {type: goal, literals: [["on", glass, left table]]}
- category: place
  scene: breakfast
  text: "put the mug on the tray"
  expect: {type: goal, literals: [["on", mug, tray]]}
- category: place
  scene: breakfast
  text: "could you set the apple on the tray for me?"
  expect: {type: goal, literals: [["on", apple, tray]]}
- category: place
  scene: breakfast
  text: "put the lemon in the bowl"
  expect: {type: goal, literals: [["on", lemon, bowl]]}
  note: "'in' an object (the bowl) is still on"
- category: place
  scene: breakfast
  text: "the juice box, could you pop that on the tray?"
  expect: {type: goal, literals: [["on", juice box, tray]]}
- category: place
  scene: breakfast
  text: "move the lemon off the tray and onto the counter"
  expect: {type: goal, literals: [["on", lemon, counter]]}

# ---------------------------------------------------------------- zone (7)
- category: zone
  scene: kitchen
  text: "move the cheezit to zone 1"
  expect: {type: goal, literals: [[in, cheezit, zone 1]]}
- category: zone
  scene: kitchen
  text: "put the glass in the dish area"
  expect: {type: goal, literals: [[in, glass, dish area]]}
- category: zone
  scene: kitchen
  text: "shift the pringles into zone two"
  expect: {type: goal, literals: [[in, pringles, zone 2]]}
- category: zone
  scene: kitchen
  text: "stick the mustard in the dish area please"
  expect: {type: goal, literals: [[in, mustard, dish area]]}
- category: zone
  scene: breakfast
  text: "drop the apple in zone three"
  expect: {type: goal, literals: [[in, apple, zone 3]]}
- category: zone
  scene: breakfast
  text: "place the mug on zone 2"
  expect: {type: goal, literals: [[in, mug, zone 2]]}
- category: zone
  scene: breakfast
  text: "can you put the juice box into zone one"
  expect: {type: goal, literals: [[in, juice box, zone 1]]}

# ---------------------------------------------------------------- pick (7)
- category: pick
  scene: breakfast
  text: "grab the mug"
  expect: {type: goal, literals: [[holding, mug]]}
- category: pick
  scene: breakfast
  text: "pick the bowl"
  expect: {type: goal, literals: [[holding, bowl]]}
- category: pick
  scene: breakfast
  text: "bring me the apple"
  expect: {type: goal, literals: [[holding, apple]]}
  note: "no destination given; the robot picks it up and holds it out"
- category: pick
  scene: kitchen
  text: "could you pick up the pringles can"
  expect: {type: goal, literals: [[holding, pringles]]}
- category: pick
  scene: kitchen
  text: "hey, hold the sponge for me"
  expect: {type: goal, literals: [[holding, sponge]]}
- category: pick
  scene: blocks
  text: "lift the blue block up"
  expect: {type: goal, literals: [[holding, blue block]]}
- category: pick
  scene: twins
  text: "would you take the yellow block for me"
  expect: {type: goal, literals: [[holding, yellow block]]}

# ---------------------------------------------------------------- put_down (6)
- category: put_down
  scene: blocks
  before: ["pick up the green block"]
  text: "now put it down"
  expect: {type: goal, literals: [["on", green block, table]]}
- category: put_down
  scene: blocks
  before: ["grab the blue block"]
  text: "ok, put the blue block down"
  expect: {type: goal, literals: [["on", blue block, table]]}
- category: put_down
  scene: twins
  before: ["lift the small green block"]
  text: "drop it"
  expect: {type: goal, literals: [["on", small green block, table]]}
- category: put_down
  scene: twins
  before: ["take red block 2"]
  text: "alright, you can put that down now"
  expect: {type: goal, literals: [["on", red block 2, table]]}
- category: put_down
  scene: breakfast
  before: ["grab the mug"]
  text: "okay, set it down"
  expect: {type: goal, literals: [["on", mug, counter]]}
- category: put_down
  scene: breakfast
  before: ["pick up the lemon"]
  text: "put the lemon down please"
  expect: {type: goal, literals: [["on", lemon, counter]]}
  note: "the lemon came from the tray, but put down = the scene's single table (counter)"

# ---------------------------------------------------------------- unstack (6)
- category: unstack
  scene: blocks
  text: "unstack the green block"
  expect: {type: goal, literals: [[not, "on", green block, yellow block]]}
- category: unstack
  scene: blocks
  text: "take the blue block off the red block"
  expect: {type: goal, literals: [[not, "on", blue block, red block]]}
- category: unstack
  scene: blocks
  text: "lift the green block off the yellow one"
  expect: {type: goal, literals: [[not, "on", green block, yellow block]]}
- category: unstack
  scene: blocks
  text: "could you unstack blue please"
  expect: {type: goal, literals: [[not, "on", blue block, red block]]}
- category: unstack
  scene: blocks
  text: "remove the block that's sitting on the red one"
  expect: {type: goal, literals: [[not, "on", blue block, red block]]}
  note: "the block on the red one is blue"
- category: unstack
  scene: blocks
  text: "get the top block off the yellow block"
  expect: {type: goal, literals: [[not, "on", green block, yellow block]]}
  note: "the block on top of yellow is green"

# ---------------------------------------------------------------- clear (6)
- category: clear
  scene: blocks
  text: "clear the red block"
  expect: {type: goal, literals: [[clear, red block]]}
- category: clear
  scene: blocks
  text: "clear off the top of the yellow block"
  expect: {type: goal, literals: [[clear, yellow block]]}
- category: clear
  scene: blocks
  text: "make sure nothing's sitting on the yellow block"
  expect: {type: goal, literals: [[clear, yellow block]]}
- category: clear
  scene: kitchen
  text: "clear the left table"
  expect: {type: goal, literals: [[not, "on", cheezit, left table], [not, "on", pringles, left table], [not, "on", bottle, left table]]}
- category: clear
  scene: kitchen
  text: "get everything off the right table"
  expect: {type: goal, literals: [[not, "on", mustard, right table], [not, "on", glass, right table], [not, "on", sponge, right table]]}
- category: clear
  scene: breakfast
  text: "empty the tray"
  expect: {type: goal, literals: [[not, "on", lemon, tray]]}
  note: "only the lemon is on the tray"

# ---------------------------------------------------------------- tower (6)
- category: tower
  scene: blocks
  text: "build a tower of yellow, blue and red"
  expect: {type: goal, literals: [["on", blue block, yellow block], ["on", red block, blue block]]}
- category: tower
  scene: blocks
  text: "make one tall tower out of all four blocks: red at the bottom, then yellow, then green, then blue on top"
  expect: {type: goal, literals: [["on", yellow block, red block], ["on", green block, yellow block], ["on", blue block, green block]]}
- category: tower
  scene: blocks
  text: "can you make a tower of green, red and blue with blue at the bottom and green on top"
  expect: {type: goal, literals: [["on", red block, blue block], ["on", green block, red block]]}
- category: tower
  scene: twins
  text: "build a tower with the big green block at the bottom, then the yellow block, then the small green one"
  expect: {type: goal, literals: [["on", yellow block, big green block], ["on", small green block, yellow block]]}
- category: tower
  scene: twins
  text: "build a tower out of red block one, red block two and the yellow block, in that order from the bottom up"
  expect: {type: goal, literals: [["on", red block 2, red block 1], ["on", yellow block, red block 2]]}
- category: tower
  scene: twins
  text: "I want a tower: red block 2 as the base, the big green block in the middle and the small green block on top"
  expect: {type: goal, literals: [["on", big green block, red block 2], ["on", small green block, big green block]]}

# ---------------------------------------------------------------- conjunction (7)
- category: conjunction
  scene: breakfast
  text: "put the bowl and the apple on the tray"
  expect: {type: goal, literals: [["on", bowl, tray], ["on", apple, tray]]}
- category: conjunction
  scene: breakfast
  text: "move the apple and the lemon into zone 3"
  expect: {type: goal, literals: [[in, apple, zone 3], [in, lemon, zone 3]]}
- category: conjunction
  scene: breakfast
  text: "set both the mug and the juice box on the tray"
  expect: {type: goal, literals: [["on", mug, tray], ["on", juice box, tray]]}
- category: conjunction
  scene: kitchen
  text: "put the cheezit on the top shelf and the pringles on the bottom shelf"
  expect: {type: goal, literals: [["on", cheezit, top shelf], ["on", pringles, bottom shelf]]}
- category: conjunction
  scene: kitchen
  text: "put the glass in the dish area and the mustard on the bottom shelf"
  expect: {type: goal, literals: [[in, glass, dish area], ["on", mustard, bottom shelf]]}
- category: conjunction
  scene: blocks
  text: "put the green block on the red block and the blue block on the yellow block"
  expect: {type: goal, literals: [["on", green block, red block], ["on", blue block, yellow block]]}
- category: conjunction
  scene: twins
  text: "stack red block 1 on red block 2 and the small green block on the yellow block"
  expect: {type: goal, literals: [["on", red block 1, red block 2], ["on", small green block, yellow block]]}

# ---------------------------------------------------------------- sequence (8)
- category: sequence
  scene: blocks
  text: "stack the green block on the red one, then put the yellow block on top"
  expect: {type: goal, literals: [["on", green block, red block], ["on", yellow block, green block]]}
  note: "'on top' = on top of the stack just built (green)"
- category: sequence
  scene: blocks
  text: "take the blue block off the red one, then put the red block on the green one"
  expect: {type: goal, literals: [[not, "on", blue block, red block], ["on", red block, green block]]}
- category: sequence
  scene: kitchen
  text: "first move the cheezit to the right table and after that put the sponge in zone 1"
  expect: {type: goal, literals: [["on", cheezit, right table], [in, sponge, zone 1]]}
- category: sequence
  scene: kitchen
  text: "grab the glass and put it on the top shelf, then move the bottle to the right table"
  expect: {type: goal, literals: [["on", glass, top shelf], ["on", bottle, right table]]}
- category: sequence
  scene: kitchen
  text: "start by putting the mustard on the left table, and when you're done with that, put the sponge on the bottom shelf"
  expect: {type: goal, literals: [["on", mustard, left table], ["on", sponge, bottom shelf]]}
- category: sequence
  scene: breakfast
  text: "put the lemon in zone 2, then the apple in zone 3"
  expect: {type: goal, literals: [[in, lemon, zone 2], [in, apple, zone 3]]}
- category: sequence
  scene: breakfast
  text: "move the mug to zone 1 and then put the bowl on the tray"
  expect: {type: goal, literals: [[in, mug, zone 1], ["on", bowl, tray]]}
- category: sequence
  scene: twins
  text: "put the yellow block on red block 1, and once that's done stack the small green block on the yellow"
  expect: {type: goal, literals: [["on", yellow block, red block 1], ["on", small green block, yellow block]]}

# ---------------------------------------------------------------- declarative (8)
- category: declarative
  scene: kitchen
  text: "I'd like the box to be on the top shelf"
  expect: {type: goal, literals: [["on", cheezit, top shelf]]}
  note: "the cheezit is the only box in the kitchen"
- category: declarative
  scene: kitchen
  text: "what I need is the glass in the dish area"
  expect: {type: goal, literals: [[in, glass, dish area]]}
- category: declarative
  scene: kitchen
  text: "the pringles need to be on the bottom shelf"
  expect: {type: goal, literals: [["on", pringles, bottom shelf]]}
- category: declarative
  scene: breakfast
  text: "my goal is to have the mug on the tray"
  expect: {type: goal, literals: [["on", mug, tray]]}
- category: declarative
  scene: breakfast
  text: "I want the apple sitting in zone 2"
  expect: {type: goal, literals: [[in, apple, zone 2]]}
- category: declarative
  scene: breakfast
  text: "I'd like the bowl and the juice box both in zone 1"
  expect: {type: goal, literals: [[in, bowl, zone 1], [in, juice box, zone 1]]}
- category: declarative
  scene: blocks
  text: "the yellow block should be on the red block"
  expect: {type: goal, literals: [["on", yellow block, red block]]}
- category: declarative
  scene: twins
  text: "it'd be great if red block 2 ended up on top of the big green block"
  expect: {type: goal, literals: [["on", red block 2, big green block]]}

# ---------------------------------------------------------------- quantifier (7)
- category: quantifier
  scene: kitchen
  text: "put everything on the left table onto the right table"
  expect: {type: goal, literals: [["on", cheezit, right table], ["on", pringles, right table], ["on", bottle, right table]]}
- category: quantifier
  scene: kitchen
  text: "put both bottles on the top shelf"
  expect: {type: goal, literals: [["on", bottle, top shelf], ["on", mustard, top shelf]]}
  note: "the kitchen's two objects of kind bottle: bottle and mustard"
- category: quantifier
  scene: kitchen
  text: "move every snack to zone 2"
  expect: {type: goal, literals: [[in, cheezit, zone 2], [in, pringles, zone 2]]}
- category: quantifier
  scene: kitchen
  text: "move all three things from the right table to the left table"
  expect: {type: goal, literals: [["on", mustard, left table], ["on", glass, left table], ["on", sponge, left table]]}
- category: quantifier
  scene: kitchen
  text: "move all three of the groceries onto the left table"
  expect: {type: goal, literals: [["on", cheezit, left table], ["on", pringles, left table], ["on", mustard, left table]]}
  note: "cheezit and pringles are already on the left table; still listed"
- category: quantifier
  scene: blocks
  text: "put all four blocks on the table"
  expect: {type: goal, literals: [["on", yellow block, table], ["on", green block, table], ["on", red block, table], ["on", blue block, table]]}
  note: "yellow and red are already on the table; still listed"
- category: quantifier
  scene: breakfast
  text: "put all the fruit in the bowl"
  expect: {type: goal, literals: [["on", apple, bowl], ["on", lemon, bowl]]}
  note: "'in' an object (the bowl) is on"

# ---------------------------------------------------------------- category (7)
- category: category
  scene: kitchen
  text: "put the snacks on the top shelf"
  expect: {type: goal, literals: [["on", cheezit, top shelf], ["on", pringles, top shelf]]}
- category: category
  scene: kitchen
  text: "move the food over to zone 1"
  expect: {type: goal, literals: [[in, cheezit, zone 1], [in, pringles, zone 1], [in, mustard, zone 1]]}
- category: category
  scene: kitchen
  text: "put the condiments on the bottom shelf"
  expect: {type: goal, literals: [["on", mustard, bottom shelf]]}
- category: category
  scene: kitchen
  text: "the groceries should go on the right table"
  expect: {type: goal, literals: [["on", cheezit, right table], ["on", pringles, right table], ["on", mustard, right table]]}
  note: "mustard is already on the right table; still listed"
- category: category
  scene: breakfast
  text: "put the fruit on the tray"
  expect: {type: goal, literals: [["on", apple, tray], ["on", lemon, tray]]}
  note: "the lemon is already on the tray; still listed"
- category: category
  scene: breakfast
  text: "could you put the drinks in zone 2"
  expect: {type: goal, literals: [[in, juice box, zone 2]]}
- category: category
  scene: breakfast
  text: "shift the fruit over to zone 1"
  expect: {type: goal, literals: [[in, apple, zone 1], [in, lemon, zone 1]]}

# ---------------------------------------------------------------- reference (12)
- category: reference
  scene: breakfast
  before: ["pick up the apple"]
  text: "put it on the tray"
  expect: {type: goal, literals: [["on", apple, tray]]}
- category: reference
  scene: breakfast
  before: ["pick up the juice box"]
  text: "drop it in zone 3"
  expect: {type: goal, literals: [[in, juice box, zone 3]]}
- category: reference
  scene: breakfast
  before: ["move the mug to zone 2"]
  text: "actually, put it on the tray instead"
  expect: {type: goal, literals: [["on", mug, tray]]}
  note: "a correction: the expectation is the new command's goal only"
- category: reference
  scene: breakfast
  text: "put the orange one in zone 1"
  expect: {type: goal, literals: [[in, juice box, zone 1]]}
  note: "the juice box is the only orange object"
- category: reference
  scene: kitchen
  before: ["grab the cheezit"]
  text: "okay now set it on the top shelf"
  expect: {type: goal, literals: [["on", cheezit, top shelf]]}
- category: reference
  scene: kitchen
  before: ["where is the mustard"]
  text: "bring it to the left table"
  expect: {type: goal, literals: [["on", mustard, left table]]}
- category: reference
  scene: kitchen
  before: ["grab the yellow one", "the mustard"]
  text: "put the other one in the dish area"
  expect: {type: goal, literals: [[in, sponge, dish area]]}
  note: "'the yellow one' was mustard or sponge; the other one = sponge"
- category: reference
  scene: blocks
  text: "take the one on top of the red block and put it on the green block"
  expect: {type: goal, literals: [["on", blue block, green block]]}
- category: reference
  scene: blocks
  text: "put the block that is on the yellow one onto the blue one"
  expect: {type: goal, literals: [["on", green block, blue block]]}
- category: reference
  scene: blocks
  text: "grab the block under the green one"
  expect: {type: goal, literals: [[holding, yellow block]]}
  note: "green sits on yellow"
- category: reference
  scene: twins
  before: ["pick up the red block", "the left one"]
  text: "now put the other one on top of it"
  expect: {type: goal, literals: [["on", red block 2, red block 1]]}
  note: "the left red block (person's view, -y) is red block 1 and is 'it'; the other one = red block 2"
- category: reference
  scene: twins
  before: ["pick up the small green block"]
  text: "now put it on the big one"
  expect: {type: goal, literals: [["on", small green block, big green block]]}
  note: "'the big one' = the big green block"

# ---------------------------------------------------------------- spatial (12)
- category: spatial
  scene: twins
  text: "pick up the leftmost block"
  expect: {type: goal, literals: [[holding, red block 1]]}
  note: "leftmost = most negative y: red block 1 at y -0.25"
- category: spatial
  scene: twins
  text: "grab the block nearest to you"
  expect: {type: goal, literals: [[holding, big green block]]}
  note: "distance to the robot: big green 0.40, red blocks 0.56, small green 0.65, yellow 0.66"
- category: spatial
  scene: twins
  text: "put the red block on the left on top of the yellow block"
  expect: {type: goal, literals: [["on", red block 1, yellow block]]}
- category: spatial
  scene: twins
  text: "stack the red block closest to the yellow one on the small green block"
  expect: {type: goal, literals: [["on", red block 1, small green block]]}
  note: "to the yellow block (0.65,-0.10): red block 1 0.21, red block 2 0.38"
- category: spatial
  scene: twins
  text: "put the block furthest from me on the yellow block"
  expect: {type: goal, literals: [["on", big green block, yellow block]]}
  note: "furthest from the person = smallest x: big green block at x 0.40"
- category: spatial
  scene: blocks
  text: "take the top block from the left stack and put it on the table"
  expect: {type: goal, literals: [["on", green block, table]]}
  note: "left stack (y -0.20) is yellow+green; its top is green"
- category: spatial
  scene: kitchen
  text: "pick up the object nearest to you"
  expect: {type: goal, literals: [[holding, bottle]]}
  note: "distance to the robot: bottle 0.45, glass 0.57, mustard 0.58, cheezit 0.62"
- category: spatial
  scene: kitchen
  text: "put the snack closest to the water bottle on the top shelf"
  expect: {type: goal, literals: [["on", cheezit, top shelf]]}
  note: "to the bottle (0.40,-0.20): cheezit 0.18, pringles 0.26"
- category: spatial
  scene: kitchen
  text: "grab the thing right next to the sponge"
  expect: {type: goal, literals: [[holding, mustard]]}
  note: "mustard is 8 cm from the sponge; everything else is over 15 cm away"
- category: spatial
  scene: breakfast
  text: "move the leftmost object into zone 1"
  expect: {type: goal, literals: [[in, mug, zone 1]]}
  note: "leftmost = most negative y: mug at y -0.15 (juice box -0.08)"
- category: spatial
  scene: breakfast
  text: "grab the fruit closest to me"
  expect: {type: goal, literals: [[holding, apple]]}
  note: "apple x 0.66 vs lemon x 0.45"
- category: spatial
  scene: breakfast
  text: "put the thing that's nearest to you on the tray"
  expect: {type: goal, literals: [["on", juice box, tray]]}
  note: "distance to the robot: juice box 0.33, sponge 0.36, bowl 0.38"

# ---------------------------------------------------------------- clarify (12)
- category: clarify
  scene: kitchen
  text: "set the cheezit on the table"
  expect: {type: clarify, candidates: [left table, right table]}
- category: clarify
  scene: kitchen
  before: ["set the cheezit on the table"]
  text: "the right one"
  expect: {type: goal, literals: [["on", cheezit, right table]]}
- category: clarify
  scene: kitchen
  text: "put the mustard on the shelf"
  expect: {type: clarify, candidates: [top shelf, bottom shelf]}
- category: clarify
  scene: kitchen
  before: ["put the mustard on the shelf"]
  text: "the top one please"
  expect: {type: goal, literals: [["on", mustard, top shelf]]}
- category: clarify
  scene: kitchen
  text: "pick up the yellow one"
  expect: {type: clarify, candidates: [mustard, sponge]}
- category: clarify
  scene: kitchen
  before: ["pick up the yellow one"]
  text: "the sponge"
  expect: {type: goal, literals: [[holding, sponge]]}
- category: clarify
  scene: twins
  text: "grab the red block"
  expect: {type: clarify, candidates: [red block 1, red block 2]}
- category: clarify
  scene: twins
  before: ["grab the red block"]
  text: "the one on the right"
  expect: {type: goal, literals: [[holding, red block 2]]}
  note: "right = most positive y: red block 2 at y 0.25"
- category: clarify
  scene: twins
  text: "stack the green block on red block 1"
  expect: {type: clarify, candidates: [big green block, small green block]}
- category: clarify
  scene: twins
  before: ["stack the green block on red block 1"]
  text: "the small one"
  expect: {type: goal, literals: [["on", small green block, red block 1]]}
- category: clarify
  scene: breakfast
  text: "put the apple in the zone"
  expect: {type: clarify, candidates: [zone 1, zone 2, zone 3]}
- category: clarify
  scene: breakfast
  before: ["put the apple in the zone"]
  text: "the middle one"
  expect: {type: goal, literals: [[in, apple, zone 2]]}
  note: "zones left to right (person's view): zone 1 y -0.30, zone 2 y -0.02, zone 3 y 0.30"

# ---------------------------------------------------------------- actions (9)
- category: actions
  scene: kitchen
  text: "could you pour some water into the glass for me"
  expect: {type: actions, actions: [[pick, bottle], [pour, glass], [place, left table]]}
- category: actions
  scene: kitchen
  text: "wipe down the right table"
  expect: {type: actions, actions: [[pick, sponge], [wipe, right table]]}
- category: actions
  scene: kitchen
  text: "put the cheezit on the top shelf and then wave"
  expect: {type: actions, actions: [[achieve, "on(cheezit, top shelf)"], [wave]]}
- category: actions
  scene: breakfast
  text: "give the counter a quick scrub with the sponge"
  expect: {type: actions, actions: [[pick, sponge], [wipe, counter]]}
- category: actions
  scene: breakfast
  text: "open your gripper"
  expect: {type: actions, actions: [[open_hand]]}
- category: actions
  scene: breakfast
  text: "move the lemon into zone 1 and then go home"
  expect: {type: actions, actions: [[achieve, "in(lemon, zone 1)"], [ready]]}
- category: actions
  scene: blocks
  text: "wave at me!"
  expect: {type: actions, actions: [[wave]]}
- category: actions
  scene: blocks
  text: "close your hand"
  expect: {type: actions, actions: [[close_hand]]}
- category: actions
  scene: twins
  text: "go back to your starting position"
  expect: {type: actions, actions: [[ready]]}

# ---------------------------------------------------------------- stop (6)
- category: stop
  scene: blocks
  text: "stop!"
  expect: {type: stop}
- category: stop
  scene: kitchen
  text: "whoa whoa, hold on, stop"
  expect: {type: stop}
- category: stop
  scene: kitchen
  text: "cancel that"
  expect: {type: stop}
- category: stop
  scene: twins
  text: "halt"
  expect: {type: stop}
- category: stop
  scene: breakfast
  text: "freeze!"
  expect: {type: stop}
- category: stop
  scene: breakfast
  text: "stop what you're doing right now"
  expect: {type: stop}

# ---------------------------------------------------------------- query (7)
- category: query
  scene: kitchen
  text: "what's on the left table?"
  expect: {type: query, question: "on", subject: left table}
- category: query
  scene: kitchen
  text: "what is in zone 1 right now"
  expect: {type: query, question: "on", subject: zone 1}
- category: query
  scene: kitchen
  text: "where's the mustard"
  expect: {type: query, question: where, subject: mustard}
- category: query
  scene: breakfast
  text: "what are you holding right now?"
  expect: {type: query, question: holding, subject: null}
- category: query
  scene: breakfast
  text: "what rules do I have at the moment?"
  expect: {type: query, question: rules, subject: null}
- category: query
  scene: blocks
  text: "what is sitting on the red block"
  expect: {type: query, question: "on", subject: red block}
- category: query
  scene: twins
  text: "tell me what you can see"
  expect: {type: query, question: see, subject: null}

# ---------------------------------------------------------------- rule_admin (7)
- category: rule_admin
  scene: kitchen
  text: "hey fetch, switch the first rule off"
  expect: {type: rule_admin, op: disable, rule: "1", value: null}
- category: rule_admin
  scene: kitchen
  text: "turn the third rule back on"
  expect: {type: rule_admin, op: enable, rule: "3", value: null}
- category: rule_admin
  scene: kitchen
  text: "get rid of the shelf rule"
  expect: {type: rule_admin, op: remove, rule: "shelf", value: null}
- category: rule_admin
  scene: breakfast
  text: "delete all my rules"
  expect: {type: rule_admin, op: remove, rule: "all", value: null}
- category: rule_admin
  scene: breakfast
  text: "rename rule one to morning tray"
  expect: {type: rule_admin, op: rename, rule: "1", value: "morning tray"}
- category: rule_admin
  scene: twins
  text: "make rule two the first one"
  expect: {type: rule_admin, op: move, rule: "2", value: "top"}
- category: rule_admin
  scene: blocks
  text: "move rule three to the very end of the list"
  expect: {type: rule_admin, op: move, rule: "3", value: "bottom"}

# ---------------------------------------------------------------- approval (8)
- category: approval
  scene: kitchen
  before: ["when the cheezit is in zone 1, move it to the top shelf"]
  text: "yes"
  expect: {type: approval, answer: "yes"}
- category: approval
  scene: kitchen
  before: ["when the cheezit is in zone 1, move it to the top shelf"]
  text: "nope"
  expect: {type: approval, answer: "no"}
- category: approval
  scene: kitchen
  before: ["when the cheezit is in zone 1, move it to the top shelf"]
  text: "no, put it on the bottom shelf instead"
  expect: {type: approval, answer: "feedback"}
- category: approval
  scene: breakfast
  before: ["every morning at 7 put the mug on the tray"]
  text: "sounds good, go ahead"
  expect: {type: approval, answer: "yes"}
- category: approval
  scene: breakfast
  before: ["every morning at 7 put the mug on the tray"]
  text: "actually make that 8 o'clock"
  expect: {type: approval, answer: "feedback"}
- category: approval
  scene: blocks
  before: ["whenever the green block is on the table, wave at me"]
  text: "no thanks, forget it"
  expect: {type: approval, answer: "no"}
- category: approval
  scene: twins
  before: ["in five minutes stack red block 1 on the yellow block"]
  text: "yep, that's right"
  expect: {type: approval, answer: "yes"}
- category: approval
  scene: twins
  before: ["in five minutes stack red block 1 on the yellow block"]
  text: "almost, but use red block 2"
  expect: {type: approval, answer: "feedback"}

# ---------------------------------------------------------------- error (10)
- category: error
  scene: blocks
  text: "pick up the purple block"
  expect: {error: UNKNOWN_OBJECT}
- category: error
  scene: blocks
  text: "move the red block into zone 1"
  expect: {error: UNKNOWN_PLACE}
  note: "the blocks scene has no zones"
- category: error
  scene: twins
  text: "put the yellow block on the yellow block"
  expect: {error: SAME_OBJECT}
- category: error
  scene: twins
  text: "the weather's lovely today, isn't it"
  expect: {error: NOT_UNDERSTOOD}
- category: error
  scene: kitchen
  text: "put the glass in the fridge"
  expect: {error: UNKNOWN_PLACE}
- category: error
  scene: kitchen
  text: "grab the spoon"
  expect: {error: UNKNOWN_OBJECT}
- category: error
  scene: kitchen
  text: "man, I'm so tired today"
  expect: {error: NOT_UNDERSTOOD}
- category: error
  scene: breakfast
  text: "put the banana on the tray"
  expect: {error: UNKNOWN_OBJECT}
- category: error
  scene: breakfast
  text: "stack the mug on itself"
  expect: {error: SAME_OBJECT}
- category: error
  scene: breakfast
  text: "put the lemon on the top shelf"
  expect: {error: UNKNOWN_PLACE}
  note: "the breakfast scene has no shelf"

- category: rule_zone
  scene: kitchen
  text: "move the cheezit to the top shelf whenever it shows up in zone 1"
  expect:
    type: rule_draft
    trigger: {class: zone, where: zone 1, what: cheezit, category: null}
    actions: [[pick, cheezit], [place, top shelf]]

- category: rule_zone
  scene: kitchen
  text: "whenever something lands in zone 2, put it on the left table"
  expect:
    type: rule_draft
    trigger: {class: zone, where: zone 2, what: null, category: null}
    actions: [[pick, it], [place, left table]]

- category: rule_zone
  scene: kitchen
  text: "if I put the glass in zone 1, pour some water into it"
  expect:
    type: rule_draft
    trigger: {class: zone, where: zone 1, what: glass, category: null}
    actions: [[pick, bottle], [pour, glass], [place, left table]]

- category: rule_zone
  scene: kitchen
  text: "hey fetch, each time there's a snack in zone 2 can you put it on the bottom shelf"
  expect:
    type: rule_draft
    trigger: {class: zone, where: zone 2, what: null, category: snacks}
    actions: [[pick, it], [place, bottom shelf]]

- category: rule_zone
  scene: kitchen
  text: "As soon as the mustard is placed in the dish area, move it over to the table on the left."
  expect:
    type: rule_draft
    trigger: {class: zone, where: dish area, what: mustard, category: null}
    actions: [[pick, mustard], [place, left table]]

- category: rule_zone
  scene: kitchen
  text: "Wave at me any time anything shows up in zone one."
  expect:
    type: rule_draft
    trigger: {class: zone, where: zone 1, what: null, category: null}
    actions: [[wave]]

- category: rule_zone
  scene: kitchen
  text: "once the pringles get put in zone 2 I want you to put them on the top shelf"
  expect:
    type: rule_draft
    trigger: {class: zone, where: zone 2, what: pringles, category: null}
    actions: [[pick, pringles], [place, top shelf]]

- category: rule_zone
  scene: kitchen
  text: "every time I drop the sponge in zone 1, wipe the left table with it"
  expect:
    type: rule_draft
    trigger: {class: zone, where: zone 1, what: sponge, category: null}
    actions: [[pick, sponge], [wipe, left table]]

- category: rule_zone
  scene: kitchen
  text: "put the water bottle in the dish area whenever it's in zone 2"
  expect:
    type: rule_draft
    trigger: {class: zone, where: zone 2, what: bottle, category: null}
    actions: [[pick, bottle], [place, dish area]]

- category: rule_zone
  scene: kitchen
  text: "if there are any groceries in zone 1, put them on the right table please"
  expect:
    type: rule_draft
    trigger: {class: zone, where: zone 1, what: null, category: groceries}
    actions: [[pick, it], [place, right table]]

- category: rule_zone
  scene: kitchen
  text: "When I place the red box in zone 2, move it to the bottom shelf."
  expect:
    type: rule_draft
    trigger: {class: zone, where: zone 2, what: cheezit, category: null}
    actions: [[pick, cheezit], [place, bottom shelf]]

- category: rule_zone
  scene: kitchen
  text: "could you, whenever the glass ends up on the left table, bring it to the dish area"
  expect:
    type: rule_draft
    trigger: {class: zone, where: left table, what: glass, category: null}
    actions: [[pick, glass], [place, dish area]]

- category: rule_zone
  scene: kitchen
  text: "hello baxter, if the yellow bottle gets put in zone 1 put it on the right table"
  expect:
    type: rule_draft
    trigger: {class: zone, where: zone 1, what: mustard, category: null}
    actions: [[pick, mustard], [place, right table]]
  note: "the yellow bottle = mustard (kind bottle, colour yellow)"

- category: rule_zone
  scene: kitchen
  text: "any time there's food in zone 2, move it to the left table"
  expect:
    type: rule_draft
    trigger: {class: zone, where: zone 2, what: null, category: food}
    actions: [[pick, it], [place, left table]]

- category: rule_zone
  scene: kitchen
  text: "Each time something is put on the top shelf, give me a wave."
  expect:
    type: rule_draft
    trigger: {class: zone, where: top shelf, what: null, category: null}
    actions: [[wave]]

- category: rule_zone
  scene: kitchen
  text: "whenever something appears in zone 1, move it into zone 2"
  expect:
    type: rule_draft
    trigger: {class: zone, where: zone 1, what: null, category: null}
    actions: [[pick, it], [place, zone 2]]

- category: rule_zone
  scene: kitchen
  text: "I'd like you to put the cheezit in the dish area as soon as I drop it in zone 2"
  expect:
    type: rule_draft
    trigger: {class: zone, where: zone 2, what: cheezit, category: null}
    actions: [[pick, cheezit], [place, dish area]]

- category: rule_zone
  scene: kitchen
  text: "if there's a bottle in zone 1 put it on the bottom shelf"
  expect:
    type: rule_draft
    trigger: {class: zone, where: zone 1, what: null, category: bottle}
    actions: [[pick, it], [place, bottom shelf]]
  note: "'a bottle' = any object of kind bottle (bottle and mustard), so category bottle and target it"

- category: rule_zone
  scene: kitchen
  text: "when the can is in zone 2 put it back on the left table"
  expect:
    type: rule_draft
    trigger: {class: zone, where: zone 2, what: pringles, category: null}
    actions: [[pick, pringles], [place, left table]]
  note: "can = kind cylinder, only the pringles"

- category: rule_zone
  scene: kitchen
  text: "Whenever I place the glass on the right table, pour water in it."
  expect:
    type: rule_draft
    trigger: {class: zone, where: right table, what: glass, category: null}
    actions: [[pick, bottle], [pour, glass], [place, left table]]

- category: rule_zone
  scene: kitchen
  text: "once there's anything on the bottom shelf, wave to me"
  expect:
    type: rule_draft
    trigger: {class: zone, where: bottom shelf, what: null, category: null}
    actions: [[wave]]

- category: rule_zone
  scene: kitchen
  text: "if the pringles can shows up in the dish area, put it on the top shelf and then wave"
  expect:
    type: rule_draft
    trigger: {class: zone, where: dish area, what: pringles, category: null}
    actions: [[pick, pringles], [place, top shelf], [wave]]
  note: "two actions in sequence: the move, then the wave"

- category: rule_zone
  scene: kitchen
  text: "every time the sponge is in zone 2 clean the right table"
  expect:
    type: rule_draft
    trigger: {class: zone, where: zone 2, what: sponge, category: null}
    actions: [[pick, sponge], [wipe, right table]]

- category: rule_zone
  scene: kitchen
  text: "take the mustard to zone 1 each time it's put on the top shelf"
  expect:
    type: rule_draft
    trigger: {class: zone, where: top shelf, what: mustard, category: null}
    actions: [[pick, mustard], [place, zone 1]]

- category: rule_zone
  scene: breakfast
  text: "put it on the tray if the mug gets put in zone 2"
  expect:
    type: rule_draft
    trigger: {class: zone, where: zone 2, what: mug, category: null}
    actions: [[pick, mug], [place, tray]]

- category: rule_zone
  scene: breakfast
  text: "if there's any fruit in zone 1, put it on the tray"
  expect:
    type: rule_draft
    trigger: {class: zone, where: zone 1, what: null, category: fruit}
    actions: [[pick, it], [place, tray]]

- category: rule_zone
  scene: breakfast
  text: "whenever something lands on the tray, wave"
  expect:
    type: rule_draft
    trigger: {class: zone, where: tray, what: null, category: null}
    actions: [[wave]]

- category: rule_zone
  scene: breakfast
  text: "If I drop the bowl in zone 3, move it to zone 1."
  expect:
    type: rule_draft
    trigger: {class: zone, where: zone 3, what: bowl, category: null}
    actions: [[pick, bowl], [place, zone 1]]

- category: rule_zone
  scene: breakfast
  text: "As soon as the juice box shows up in zone two, put it on the tray."
  expect:
    type: rule_draft
    trigger: {class: zone, where: zone 2, what: juice box, category: null}
    actions: [[pick, juice box], [place, tray]]

- category: rule_zone
  scene: breakfast
  text: "each time I put the coffee mug in zone 3 pour the juice into it"
  expect:
    type: rule_draft
    trigger: {class: zone, where: zone 3, what: mug, category: null}
    actions: [[pick, juice box], [pour, mug], [place, counter]]
  note: "pour source is the juice box, which stands on the counter now"

- category: rule_zone
  scene: breakfast
  text: "any time there's a cup in zone 1, set it on the tray for me"
  expect:
    type: rule_draft
    trigger: {class: zone, where: zone 1, what: null, category: cup}
    actions: [[pick, it], [place, tray]]
  note: "'a cup' = any object of kind cup (mug and bowl), so category cup and target it"

- category: rule_zone
  scene: breakfast
  text: "once the apple is on the tray, move it to zone 2"
  expect:
    type: rule_draft
    trigger: {class: zone, where: tray, what: apple, category: null}
    actions: [[pick, apple], [place, zone 2]]

- category: rule_zone
  scene: breakfast
  text: "whenever I place the sponge in zone 1, wipe down the tray"
  expect:
    type: rule_draft
    trigger: {class: zone, where: zone 1, what: sponge, category: null}
    actions: [[pick, sponge], [wipe, tray]]

- category: rule_zone
  scene: breakfast
  text: "hey fetch, if anything ends up in zone 3 please put it back on the counter"
  expect:
    type: rule_draft
    trigger: {class: zone, where: zone 3, what: null, category: null}
    actions: [[pick, it], [place, counter]]

- category: rule_zone
  scene: breakfast
  text: "put the lemon in zone 3 every time it's placed on the worktop"
  expect:
    type: rule_draft
    trigger: {class: zone, where: counter, what: lemon, category: null}
    actions: [[pick, lemon], [place, zone 3]]
  note: "worktop is an alias of counter"

- category: rule_zone
  scene: breakfast
  text: "if there are drinks in zone 2 move them onto the tray"
  expect:
    type: rule_draft
    trigger: {class: zone, where: zone 2, what: null, category: drinks}
    actions: [[pick, it], [place, tray]]

- category: rule_zone
  scene: breakfast
  text: "when the cereal bowl gets put on the tray, give me a wave"
  expect:
    type: rule_draft
    trigger: {class: zone, where: tray, what: bowl, category: null}
    actions: [[wave]]

- category: rule_zone
  scene: breakfast
  text: "Whenever there's food in zone 1, put it in zone 3."
  expect:
    type: rule_draft
    trigger: {class: zone, where: zone 1, what: null, category: food}
    actions: [[pick, it], [place, zone 3]]

- category: rule_zone
  scene: blocks
  text: "whenever the green block is put on the table, wave at me"
  expect:
    type: rule_draft
    trigger: {class: zone, where: table, what: green block, category: null}
    actions: [[wave]]

- category: rule_zone
  scene: twins
  text: "each time a block lands on the table, say hi"
  expect:
    type: rule_draft
    trigger: {class: zone, where: table, what: null, category: block}
    actions: [[wave]]
  note: "'a block' = any object of kind block"

# ---------------------------------------------------------------- rule_time
- category: rule_time
  scene: kitchen
  text: "in 90 seconds put the cheezit on the top shelf"
  expect:
    type: rule_draft
    trigger: {class: time, after_s: 90}
    actions: [[pick, cheezit], [place, top shelf]]

- category: rule_time
  scene: kitchen
  text: "after six minutes have gone by, move the glass to the dish area"
  expect:
    type: rule_draft
    trigger: {class: time, after_s: 360}
    actions: [[pick, glass], [place, dish area]]

- category: rule_time
  scene: kitchen
  text: "In a quarter of an hour, wipe the left table."
  expect:
    type: rule_draft
    trigger: {class: time, after_s: 900}
    actions: [[pick, sponge], [wipe, left table]]

- category: rule_time
  scene: kitchen
  text: "wait two minutes and then pour water into the glass"
  expect:
    type: rule_draft
    trigger: {class: time, after_s: 120}
    actions: [[pick, bottle], [pour, glass], [place, left table]]

- category: rule_time
  scene: kitchen
  text: "put the pringles on the bottom shelf in two and a half minutes"
  expect:
    type: rule_draft
    trigger: {class: time, after_s: 150}
    actions: [[pick, pringles], [place, bottom shelf]]

- category: rule_time
  scene: kitchen
  text: "hey fetch, forty-five seconds from now give me a wave"
  expect:
    type: rule_draft
    trigger: {class: time, after_s: 45}
    actions: [[wave]]

- category: rule_time
  scene: kitchen
  text: "in half an hour move everything in the dish area to the left table"
  expect:
    type: rule_draft
    trigger: {class: time, after_s: 1800}
    actions: [[pick, it], [place, left table]]

- category: rule_time
  scene: kitchen
  text: "could you take the mustard to zone 1 in ten minutes?"
  expect:
    type: rule_draft
    trigger: {class: time, after_s: 600}
    actions: [[pick, mustard], [place, zone 1]]

- category: rule_time
  scene: kitchen
  text: "After a minute and a half, put the water bottle on the right table."
  expect:
    type: rule_draft
    trigger: {class: time, after_s: 90}
    actions: [[pick, bottle], [place, right table]]

- category: rule_time
  scene: kitchen
  text: "an hour from now I want the sponge put in zone 2"
  expect:
    type: rule_draft
    trigger: {class: time, after_s: 3600}
    actions: [[pick, sponge], [place, zone 2]]
  note: "declarative wording of a delayed move"

- category: rule_time
  scene: kitchen
  text: "in 3 mins clear out whatever's in the dish area onto the bottom shelf"
  expect:
    type: rule_draft
    trigger: {class: time, after_s: 180}
    actions: [[pick, it], [place, bottom shelf]]
  note: "moving the contents of the dish area, target it"

- category: rule_time
  scene: breakfast
  text: "in 20 seconds put the mug on the tray"
  expect:
    type: rule_draft
    trigger: {class: time, after_s: 20}
    actions: [[pick, mug], [place, tray]]

- category: rule_time
  scene: breakfast
  text: "wait five minutes, then move the apple into zone 3"
  expect:
    type: rule_draft
    trigger: {class: time, after_s: 300}
    actions: [[pick, apple], [place, zone 3]]

- category: rule_time
  scene: breakfast
  text: "After three quarters of an hour, wipe the counter."
  expect:
    type: rule_draft
    trigger: {class: time, after_s: 2700}
    actions: [[pick, sponge], [wipe, counter]]

- category: rule_time
  scene: breakfast
  text: "pour the juice into the bowl in two minutes' time"
  expect:
    type: rule_draft
    trigger: {class: time, after_s: 120}
    actions: [[pick, juice box], [pour, bowl], [place, counter]]

- category: rule_time
  scene: breakfast
  text: "hello baxter, half a minute from now put the lemon on the worktop"
  expect:
    type: rule_draft
    trigger: {class: time, after_s: 30}
    actions: [[pick, lemon], [place, counter]]

- category: rule_time
  scene: blocks
  text: "in 30 seconds put the green block on the table"
  expect:
    type: rule_draft
    trigger: {class: time, after_s: 30}
    actions: [[pick, green block], [place, table]]

- category: rule_time
  scene: blocks
  text: "after two minutes, move the blue one onto the green one"
  expect:
    type: rule_draft
    trigger: {class: time, after_s: 120}
    actions: [[pick, blue block], [place, green block]]
  note: "destination is an object; the action is [place, P] with P = green block"

- category: rule_time
  scene: blocks
  text: "wave in an hour and a half"
  expect:
    type: rule_draft
    trigger: {class: time, after_s: 5400}
    actions: [[wave]]

- category: rule_time
  scene: blocks
  text: "once fifteen seconds have passed, put the blue block down on the table"
  expect:
    type: rule_draft
    trigger: {class: time, after_s: 15}
    actions: [[pick, blue block], [place, table]]
  note: "'once' introduces a delay here, not a zone trigger"

- category: rule_time
  scene: twins
  text: "in 5 minutes put the small green block on the big green one"
  expect:
    type: rule_draft
    trigger: {class: time, after_s: 300}
    actions: [[pick, small green block], [place, big green block]]
  note: "destination is an object; [place, big green block]"

- category: rule_time
  scene: twins
  text: "In a minute, stack the red block on the left onto the yellow block."
  expect:
    type: rule_draft
    trigger: {class: time, after_s: 60}
    actions: [[pick, red block 1], [place, yellow block]]
  note: "left = most negative y = red block 1; destination is an object"

- category: rule_time
  scene: twins
  text: "give me a wave in twelve seconds"
  expect:
    type: rule_draft
    trigger: {class: time, after_s: 12}
    actions: [[wave]]

- category: rule_time
  scene: twins
  text: "after 4 minutes, put the yellow block on the red one on the right"
  expect:
    type: rule_draft
    trigger: {class: time, after_s: 240}
    actions: [[pick, yellow block], [place, red block 2]]
  note: "right = most positive y = red block 2; destination is an object"

- category: rule_time
  scene: twins
  text: "wait 45 seconds and then put the little green block on the left red block"
  expect:
    type: rule_draft
    trigger: {class: time, after_s: 45}
    actions: [[pick, small green block], [place, red block 1]]
  note: "little = small green block; left red block = red block 1; destination is an object"

# ---------------------------------------------------------------- rule_periodic
- category: rule_periodic
  scene: kitchen
  text: "every quarter hour wipe the right table"
  expect:
    type: rule_draft
    trigger: {class: time, every_s: 900}
    actions: [[pick, sponge], [wipe, right table]]

- category: rule_periodic
  scene: kitchen
  text: "Every half hour, move everything in the dish area to the top shelf."
  expect:
    type: rule_draft
    trigger: {class: time, every_s: 1800}
    actions: [[pick, it], [place, top shelf]]

- category: rule_periodic
  scene: kitchen
  text: "wave at me every 5 minutes"
  expect:
    type: rule_draft
    trigger: {class: time, every_s: 300}
    actions: [[wave]]

- category: rule_periodic
  scene: kitchen
  text: "Every ten minutes, pour some water into the glass."
  expect:
    type: rule_draft
    trigger: {class: time, every_s: 600}
    actions: [[pick, bottle], [pour, glass], [place, left table]]

- category: rule_periodic
  scene: kitchen
  text: "hey fetch, once an hour put the cheezit back on the left table"
  expect:
    type: rule_draft
    trigger: {class: time, every_s: 3600}
    actions: [[pick, cheezit], [place, left table]]
  note: "'once an hour' is periodic, not a zone 'once'"

- category: rule_periodic
  scene: kitchen
  text: "every 90 seconds take the mustard to the dish area"
  expect:
    type: rule_draft
    trigger: {class: time, every_s: 90}
    actions: [[pick, mustard], [place, dish area]]

- category: rule_periodic
  scene: kitchen
  text: "put the pringles in zone 2 every twenty minutes"
  expect:
    type: rule_draft
    trigger: {class: time, every_s: 1200}
    actions: [[pick, pringles], [place, zone 2]]

- category: rule_periodic
  scene: kitchen
  text: "hourly, clean the left table with the sponge"
  expect:
    type: rule_draft
    trigger: {class: time, every_s: 3600}
    actions: [[pick, sponge], [wipe, left table]]

- category: rule_periodic
  scene: kitchen
  text: "every two and a half minutes move anything in the dish area onto the bottom shelf"
  expect:
    type: rule_draft
    trigger: {class: time, every_s: 150}
    actions: [[pick, it], [place, bottom shelf]]

- category: rule_periodic
  scene: breakfast
  text: "every 45 seconds, give a wave"
  expect:
    type: rule_draft
    trigger: {class: time, every_s: 45}
    actions: [[wave]]

- category: rule_periodic
  scene: breakfast
  text: "put the mug on the tray every fifteen minutes"
  expect:
    type: rule_draft
    trigger: {class: time, every_s: 900}
    actions: [[pick, mug], [place, tray]]

- category: rule_periodic
  scene: breakfast
  text: "every three hours wipe the worktop please"
  expect:
    type: rule_draft
    trigger: {class: time, every_s: 10800}
    actions: [[pick, sponge], [wipe, counter]]

- category: rule_periodic
  scene: breakfast
  text: "Every 2 minutes move the apple into zone 1."
  expect:
    type: rule_draft
    trigger: {class: time, every_s: 120}
    actions: [[pick, apple], [place, zone 1]]

- category: rule_periodic
  scene: blocks
  text: "every 30 seconds put the green block on the table"
  expect:
    type: rule_draft
    trigger: {class: time, every_s: 30}
    actions: [[pick, green block], [place, table]]

- category: rule_periodic
  scene: blocks
  text: "wave once every minute please"
  expect:
    type: rule_draft
    trigger: {class: time, every_s: 60}
    actions: [[wave]]

- category: rule_periodic
  scene: blocks
  text: "every forty minutes do a little dance"
  expect:
    type: rule_draft
    trigger: {class: time, every_s: 2400}
    actions: [[wave]]

- category: rule_periodic
  scene: twins
  text: "every 10 minutes stack the small green block on the big one"
  expect:
    type: rule_draft
    trigger: {class: time, every_s: 600}
    actions: [[pick, small green block], [place, big green block]]
  note: "the big one = big green block; destination is an object"

- category: rule_periodic
  scene: twins
  text: "every thirty seconds, say hi"
  expect:
    type: rule_draft
    trigger: {class: time, every_s: 30}
    actions: [[wave]]

- category: rule_periodic
  scene: twins
  text: "every hour and a half put the yellow block on the left red block"
  expect:
    type: rule_draft
    trigger: {class: time, every_s: 5400}
    actions: [[pick, yellow block], [place, red block 1]]
  note: "left red block = red block 1; destination is an object"

- category: rule_periodic
  scene: twins
  text: "every 3 minutes move the right red block onto the yellow block"
  expect:
    type: rule_draft
    trigger: {class: time, every_s: 180}
    actions: [[pick, red block 2], [place, yellow block]]
  note: "right red block = red block 2; destination is an object"

# ---------------------------------------------------------------- rule_time_of_day
- category: rule_time_of_day
  scene: kitchen
  text: "every day at half past seven put the glass in the dish area"
  expect:
    type: rule_draft
    trigger: {class: time, at: "07:30", weekdays: []}
    actions: [[pick, glass], [place, dish area]]

- category: rule_time_of_day
  scene: kitchen
  text: "at midnight wipe the right table"
  expect:
    type: rule_draft
    trigger: {class: time, at: "00:00", weekdays: []}
    actions: [[pick, sponge], [wipe, right table]]

- category: rule_time_of_day
  scene: kitchen
  text: "At noon every day, move the cheezit to the top shelf."
  expect:
    type: rule_draft
    trigger: {class: time, at: "12:00", weekdays: []}
    actions: [[pick, cheezit], [place, top shelf]]

- category: rule_time_of_day
  scene: kitchen
  text: "every weekday at 7:15 am pour water into the glass"
  expect:
    type: rule_draft
    trigger: {class: time, at: "07:15", weekdays: [mon, tue, wed, thu, fri]}
    actions: [[pick, bottle], [pour, glass], [place, left table]]

- category: rule_time_of_day
  scene: kitchen
  text: "on weekends at 10 put the pringles on the right table"
  expect:
    type: rule_draft
    trigger: {class: time, at: "10:00", weekdays: [sat, sun]}
    actions: [[pick, pringles], [place, right table]]
  note: "'at 10' with no am/pm read as 10 in the morning"

- category: rule_time_of_day
  scene: kitchen
  text: "tonight at 9, wave at me"
  expect:
    type: rule_draft
    trigger: {class: time, at: "21:00", weekdays: []}
    actions: [[wave]]

- category: rule_time_of_day
  scene: kitchen
  text: "every morning at 8 move everything in the dish area to the bottom shelf"
  expect:
    type: rule_draft
    trigger: {class: time, at: "08:00", weekdays: []}
    actions: [[pick, it], [place, bottom shelf]]

- category: rule_time_of_day
  scene: kitchen
  text: "at 21:30 put the mustard on the left table"
  expect:
    type: rule_draft
    trigger: {class: time, at: "21:30", weekdays: []}
    actions: [[pick, mustard], [place, left table]]

- category: rule_time_of_day
  scene: kitchen
  text: "Every Monday at 6 pm, take the bottle to zone 2."
  expect:
    type: rule_draft
    trigger: {class: time, at: "18:00", weekdays: [mon]}
    actions: [[pick, bottle], [place, zone 2]]

- category: rule_time_of_day
  scene: kitchen
  text: "hey fetch, on Tuesdays and Thursdays at a quarter to five in the afternoon, clean the left table"
  expect:
    type: rule_draft
    trigger: {class: time, at: "16:45", weekdays: [tue, thu]}
    actions: [[pick, sponge], [wipe, left table]]

- category: rule_time_of_day
  scene: breakfast
  text: "every morning at 7 put the mug on the tray"
  expect:
    type: rule_draft
    trigger: {class: time, at: "07:00", weekdays: []}
    actions: [[pick, mug], [place, tray]]

- category: rule_time_of_day
  scene: breakfast
  text: "at 6:45 every weekday pour the juice into the coffee mug"
  expect:
    type: rule_draft
    trigger: {class: time, at: "06:45", weekdays: [mon, tue, wed, thu, fri]}
    actions: [[pick, juice box], [pour, mug], [place, counter]]

- category: rule_time_of_day
  scene: breakfast
  text: "Saturdays at half past nine, move the bowl to zone 2"
  expect:
    type: rule_draft
    trigger: {class: time, at: "09:30", weekdays: [sat]}
    actions: [[pick, bowl], [place, zone 2]]

- category: rule_time_of_day
  scene: breakfast
  text: "each evening at 8 pm wipe down the counter"
  expect:
    type: rule_draft
    trigger: {class: time, at: "20:00", weekdays: []}
    actions: [[pick, sponge], [wipe, counter]]

- category: rule_time_of_day
  scene: breakfast
  text: "on Sundays at noon put the apple on the tray"
  expect:
    type: rule_draft
    trigger: {class: time, at: "12:00", weekdays: [sun]}
    actions: [[pick, apple], [place, tray]]

- category: rule_time_of_day
  scene: breakfast
  text: "at 10:05 in the morning every day give me a wave"
  expect:
    type: rule_draft
    trigger: {class: time, at: "10:05", weekdays: []}
    actions: [[wave]]

- category: rule_time_of_day
  scene: breakfast
  text: "put the lemon in zone 1 at five past six pm"
  expect:
    type: rule_draft
    trigger: {class: time, at: "18:05", weekdays: []}
    actions: [[pick, lemon], [place, zone 1]]

- category: rule_time_of_day
  scene: blocks
  text: "every day at 3 in the afternoon put the green block on the table"
  expect:
    type: rule_draft
    trigger: {class: time, at: "15:00", weekdays: []}
    actions: [[pick, green block], [place, table]]

- category: rule_time_of_day
  scene: blocks
  text: "at 11:30 am on Fridays, wave"
  expect:
    type: rule_draft
    trigger: {class: time, at: "11:30", weekdays: [fri]}
    actions: [[wave]]

- category: rule_time_of_day
  scene: twins
  text: "at a quarter past two pm every day put the small green block on the big green block"
  expect:
    type: rule_draft
    trigger: {class: time, at: "14:15", weekdays: []}
    actions: [[pick, small green block], [place, big green block]]
  note: "destination is an object"

- category: rule_time_of_day
  scene: twins
  text: "every weekend at 9 in the morning, say hi"
  expect:
    type: rule_draft
    trigger: {class: time, at: "09:00", weekdays: [sat, sun]}
    actions: [[wave]]

- category: rule_time_of_day
  scene: twins
  text: "On Wednesdays at 17:00 move the yellow block onto the left red block."
  expect:
    type: rule_draft
    trigger: {class: time, at: "17:00", weekdays: [wed]}
    actions: [[pick, yellow block], [place, red block 1]]
  note: "left red block = red block 1; destination is an object"

# ---------------------------------------------------------------- rule_zone_time
- category: rule_zone_time
  scene: kitchen
  text: "once the cheezit has sat in zone 1 for a minute, move it to the top shelf"
  expect:
    type: rule_draft
    trigger: {class: zone_time, where: zone 1, seconds: 60, what: cheezit, category: null}
    actions: [[pick, cheezit], [place, top shelf]]

- category: rule_zone_time
  scene: kitchen
  text: "if the cup remains in zone 2 for 30 seconds, put it in the dish area"
  expect:
    type: rule_draft
    trigger: {class: zone_time, where: zone 2, seconds: 30, what: glass, category: null}
    actions: [[pick, glass], [place, dish area]]
  note: "the cup = glass, the only object of kind cup in kitchen"

- category: rule_zone_time
  scene: kitchen
  text: "when the mustard is in zone 2, wait 10 seconds and then put it on the left table"
  expect:
    type: rule_draft
    trigger: {class: zone_time, where: zone 2, seconds: 10, what: mustard, category: null}
    actions: [[pick, mustard], [place, left table]]

- category: rule_zone_time
  scene: kitchen
  text: "if the pringles stay in zone 1 for longer than 20 seconds, put them on the bottom shelf"
  expect:
    type: rule_draft
    trigger: {class: zone_time, where: zone 1, seconds: 20, what: pringles, category: null}
    actions: [[pick, pringles], [place, bottom shelf]]

- category: rule_zone_time
  scene: kitchen
  text: "whenever something has been left in the dish area for five minutes, move it to the top shelf"
  expect:
    type: rule_draft
    trigger: {class: zone_time, where: dish area, seconds: 300, what: null, category: null}
    actions: [[pick, it], [place, top shelf]]

- category: rule_zone_time
  scene: kitchen
  text: "hey fetch, if anything sits in zone 2 for more than two minutes, wave at me"
  expect:
    type: rule_draft
    trigger: {class: zone_time, where: zone 2, seconds: 120, what: null, category: null}
    actions: [[wave]]

- category: rule_zone_time
  scene: kitchen
  text: "move the water bottle to the right table if it's been in zone 1 for ninety seconds"
  expect:
    type: rule_draft
    trigger: {class: zone_time, where: zone 1, seconds: 90, what: bottle, category: null}
    actions: [[pick, bottle], [place, right table]]

- category: rule_zone_time
  scene: kitchen
  text: "If a snack stays in zone 2 for 45 seconds, put it on the top shelf."
  expect:
    type: rule_draft
    trigger: {class: zone_time, where: zone 2, seconds: 45, what: null, category: snacks}
    actions: [[pick, it], [place, top shelf]]

- category: rule_zone_time
  scene: kitchen
  text: "When the glass has been sitting on the right table for a quarter of an hour, pour water into it."
  expect:
    type: rule_draft
    trigger: {class: zone_time, where: right table, seconds: 900, what: glass, category: null}
    actions: [[pick, bottle], [pour, glass], [place, left table]]

- category: rule_zone_time
  scene: kitchen
  text: "as soon as the sponge has been in zone 1 for 15 seconds, wipe the left table"
  expect:
    type: rule_draft
    trigger: {class: zone_time, where: zone 1, seconds: 15, what: sponge, category: null}
    actions: [[pick, sponge], [wipe, left table]]

- category: rule_zone_time
  scene: kitchen
  text: "if there's been food in the dish area for ten minutes, put it on the bottom shelf"
  expect:
    type: rule_draft
    trigger: {class: zone_time, where: dish area, seconds: 600, what: null, category: food}
    actions: [[pick, it], [place, bottom shelf]]

- category: rule_zone_time
  scene: kitchen
  text: "each time the red box stays in zone 2 for half a minute, take it to zone 1"
  expect:
    type: rule_draft
    trigger: {class: zone_time, where: zone 2, seconds: 30, what: cheezit, category: null}
    actions: [[pick, cheezit], [place, zone 1]]

- category: rule_zone_time
  scene: kitchen
  text: "put the mustard back on the right table once it has been on the top shelf for an hour"
  expect:
    type: rule_draft
    trigger: {class: zone_time, where: top shelf, seconds: 3600, what: mustard, category: null}
    actions: [[pick, mustard], [place, right table]]

- category: rule_zone_time
  scene: kitchen
  text: "if the glass is still in zone 1 after 2 minutes, move it into the dish area"
  expect:
    type: rule_draft
    trigger: {class: zone_time, where: zone 1, seconds: 120, what: glass, category: null}
    actions: [[pick, glass], [place, dish area]]
  note: "'still in zone 1 after 2 minutes' read as a dwell of 120 s"

- category: rule_zone_time
  scene: kitchen
  text: "when there's something in zone 1, wait twenty seconds, then put it on the right table"
  expect:
    type: rule_draft
    trigger: {class: zone_time, where: zone 1, seconds: 20, what: null, category: null}
    actions: [[pick, it], [place, right table]]

- category: rule_zone_time
  scene: kitchen
  text: "whenever a bottle has been in zone 2 for a minute and a half, put it on the bottom shelf"
  expect:
    type: rule_draft
    trigger: {class: zone_time, where: zone 2, seconds: 90, what: null, category: bottle}
    actions: [[pick, it], [place, bottom shelf]]
  note: "'a bottle' = any object of kind bottle, so category bottle and target it"

- category: rule_zone_time
  scene: kitchen
  text: "if the pringles can is left on the bottom shelf for over three minutes, give me a wave"
  expect:
    type: rule_draft
    trigger: {class: zone_time, where: bottom shelf, seconds: 180, what: pringles, category: null}
    actions: [[wave]]

- category: rule_zone_time
  scene: breakfast
  text: "once the mug has sat on the tray for a minute, put it in zone 3"
  expect:
    type: rule_draft
    trigger: {class: zone_time, where: tray, seconds: 60, what: mug, category: null}
    actions: [[pick, mug], [place, zone 3]]

- category: rule_zone_time
  scene: breakfast
  text: "if the bowl stays in zone 3 for longer than 20 seconds, move it onto the tray"
  expect:
    type: rule_draft
    trigger: {class: zone_time, where: zone 3, seconds: 20, what: bowl, category: null}
    actions: [[pick, bowl], [place, tray]]

- category: rule_zone_time
  scene: breakfast
  text: "whenever any fruit stays in zone 1 for 2 minutes, put it on the tray"
  expect:
    type: rule_draft
    trigger: {class: zone_time, where: zone 1, seconds: 120, what: null, category: fruit}
    actions: [[pick, it], [place, tray]]

- category: rule_zone_time
  scene: breakfast
  text: "If the juice box is in zone 2 for five seconds, wave."
  expect:
    type: rule_draft
    trigger: {class: zone_time, where: zone 2, seconds: 5, what: juice box, category: null}
    actions: [[wave]]

- category: rule_zone_time
  scene: breakfast
  text: "when the apple is in zone 3, wait 8 seconds and then move it to zone 1"
  expect:
    type: rule_draft
    trigger: {class: zone_time, where: zone 3, seconds: 8, what: apple, category: null}
    actions: [[pick, apple], [place, zone 1]]

- category: rule_zone_time
  scene: breakfast
  text: "if anything is left on the tray for ten minutes, put it back on the counter"
  expect:
    type: rule_draft
    trigger: {class: zone_time, where: tray, seconds: 600, what: null, category: null}
    actions: [[pick, it], [place, counter]]

- category: rule_zone_time
  scene: breakfast
  text: "As soon as the sponge has been in zone 1 for thirty seconds, wipe the tray."
  expect:
    type: rule_draft
    trigger: {class: zone_time, where: zone 1, seconds: 30, what: sponge, category: null}
    actions: [[pick, sponge], [wipe, tray]]

- category: rule_zone_time
  scene: breakfast
  text: "hey fetch, if the coffee mug sits in zone 2 for 40 seconds, pour the juice into it"
  expect:
    type: rule_draft
    trigger: {class: zone_time, where: zone 2, seconds: 40, what: mug, category: null}
    actions: [[pick, juice box], [pour, mug], [place, counter]]
  note: "pour source is the juice box, which stands on the counter now"

- category: rule_zone_time
  scene: breakfast
  text: "put the lemon on the worktop if it remains on the tray for an hour"
  expect:
    type: rule_draft
    trigger: {class: zone_time, where: tray, seconds: 3600, what: lemon, category: null}
    actions: [[pick, lemon], [place, counter]]

- category: rule_zone_time
  scene: breakfast
  text: "if a cup stays in zone 3 for over a minute, move it to zone 2"
  expect:
    type: rule_draft
    trigger: {class: zone_time, where: zone 3, seconds: 60, what: null, category: cup}
    actions: [[pick, it], [place, zone 2]]
  note: "'a cup' = any object of kind cup (mug and bowl)"

- category: rule_zone_time
  scene: twins
  text: "if the yellow block stays on the table for five minutes, wave at me"
  expect:
    type: rule_draft
    trigger: {class: zone_time, where: table, seconds: 300, what: yellow block, category: null}
    actions: [[wave]]
