# The `heldout2` language corpus: 200 commands over examples/scenes/, written from situations on 2026-12-24 by a writer who never read the parser, following tests/language/unseen-conventions.md; frozen: never edit an expectation to match the parser's output without a `note:` beside it that says why.
#
# Spatial expectations were computed by a small script from the scene coordinates (an object
# `on:` another object takes that object's position; person at x=1.2 facing the robot, the
# person's left = -y; left/leftmost = most negative y, right = most positive y;
# front/closest/nearest to me = largest x, back/far = smallest x; "nearest to you / closest to
# the robot" = smallest distance to the origin; next to = within 15 cm horizontally), and
# every one was checked by hand; ties were avoided.
#
# One convention beyond the conventions file: picking up several objects at once ("grab the
# mug and the bowl", "pick up both red blocks") is {error: ONE_AT_A_TIME} (the hand holds one
# thing), while "pick up A and B and put them on P" is a goal with both placements.

# ---------------------------------------------------------------- stack
- category: stack
  scene: blocks
  text: "hey baxter, would you mind putting the yellow block on top of the blue block?"
  expect: {type: goal, literals: [["on", yellow block, blue block]]}
- category: stack
  scene: twins
  text: "big green goes on top of red block 2"
  expect: {type: goal, literals: [["on", big green block, red block 2]]}
- category: stack
  scene: kitchen
  text: "stack the sponge onto the red box"
  expect: {type: goal, literals: [["on", sponge, cheezit]]}
  note: "the red box = the cheezit (colour + kind, the only box)"
- category: stack
  scene: breakfast
  text: "mug on top of the bowl, ta"
  expect: {type: goal, literals: [["on", mug, bowl]]}

# ---------------------------------------------------------------- place
- category: place
  scene: kitchen
  text: "the mustard belongs on the top shelf, could you put it there"
  expect: {type: goal, literals: [["on", mustard, top shelf]]}
- category: place
  scene: breakfast
  text: "I'd appreciate it if you moved the bowl over to the tray"
  expect: {type: goal, literals: [["on", bowl, tray]]}
- category: place
  scene: kitchen
  text: "glass onto the left table"
  expect: {type: goal, literals: [["on", glass, left table]]}
- category: place
  scene: kitchen
  text: "put the pringles on the bottom shelf - sorry, I meant the top shelf"
  expect: {type: goal, literals: [["on", pringles, top shelf]]}
  note: "a correction: the destination said last replaces the first one"

# ---------------------------------------------------------------- zone
- category: zone
  scene: kitchen
  text: "drop the cheezit into zone two for me"
  expect: {type: goal, literals: [["in", cheezit, zone 2]]}
  note: "'drop X into zone two' has a destination, so it is a placement, not a put-down"
- category: zone
  scene: breakfast
  text: "I need the lemon over in zone 2"
  expect: {type: goal, literals: [["in", lemon, zone 2]]}
- category: zone
  scene: kitchen
  text: "could you slide the mustard across to the dish area"
  expect: {type: goal, literals: [["in", mustard, dish area]]}
- category: zone
  scene: breakfast
  text: "let's have the mug in zone three"
  expect: {type: goal, literals: [["in", mug, zone 3]]}

# ---------------------------------------------------------------- pick
- category: pick
  scene: blocks
  text: "hey fetch, lift up the red one"
  expect: {type: goal, literals: [[holding, red block]]}
  note: "only one red object in blocks; the blue block on it does not change the goal"
- category: pick
  scene: kitchen
  text: "grab me the pringles"
  expect: {type: goal, literals: [[holding, pringles]]}
- category: pick
  scene: breakfast
  text: "the lemon, can you grab that"
  expect: {type: goal, literals: [[holding, lemon]]}
- category: pick
  scene: twins
  text: "Take hold of red block 1."
  expect: {type: goal, literals: [[holding, red block 1]]}

# ---------------------------------------------------------------- put_down
- category: put_down
  scene: twins
  before: ["grab the yellow block"]
  text: "put that down"
  expect: {type: goal, literals: [["on", yellow block, table]]}
- category: put_down
  scene: blocks
  before: ["hold the red block"]
  text: "set it back down, thanks"
  expect: {type: goal, literals: [["on", red block, table]]}
- category: put_down
  scene: breakfast
  before: ["take the juice box"]
  text: "put the juice carton back down"
  expect: {type: goal, literals: [["on", juice box, counter]]}
- category: put_down
  scene: twins
  before: ["pick up red block 2"]
  text: "alright, put it down again"
  expect: {type: goal, literals: [["on", red block 2, table]]}

# ---------------------------------------------------------------- unstack
- category: unstack
  scene: blocks
  text: "could you remove the blue block from on top of the red block"
  expect: {type: goal, literals: [[not, "on", blue block, red block]]}
- category: unstack
  scene: blocks
  text: "the green block shouldn't be on the yellow one anymore"
  expect: {type: goal, literals: [[not, "on", green block, yellow block]]}
- category: unstack
  scene: blocks
  text: "unstack whatever's sitting on the yellow block"
  expect: {type: goal, literals: [[not, "on", green block, yellow block]]}
  note: "the green block is the one on the yellow block"
- category: unstack
  scene: blocks
  text: "lift blue off red"
  expect: {type: goal, literals: [[not, "on", blue block, red block]]}

# ---------------------------------------------------------------- clear
- category: clear
  scene: blocks
  text: "I need the top of the yellow block clear"
  expect: {type: goal, literals: [[clear, yellow block]]}
- category: clear
  scene: blocks
  text: "make sure there's nothing on the red block"
  expect: {type: goal, literals: [[clear, red block]]}
- category: clear
  scene: kitchen
  text: "can you clear everything off the table on the left for me"
  expect: {type: goal, literals: [[not, "on", cheezit, left table], [not, "on", pringles, left table], [not, "on", bottle, left table]]}
- category: clear
  scene: breakfast
  text: "the counter needs clearing"
  expect: {type: goal, literals: [[not, "on", mug, counter], [not, "on", bowl, counter], [not, "on", apple, counter], [not, "on", juice box, counter], [not, "on", sponge, counter]]}
  note: "the lemon stands on the tray, not on the counter; the tray is a surface, not an object"

# ---------------------------------------------------------------- tower
- category: tower
  scene: blocks
  text: "make a tower that goes, from top to bottom: yellow, red, blue"
  expect: {type: goal, literals: [["on", red block, blue block], ["on", yellow block, red block]]}
  note: "listed top first, so blue is the bottom"
- category: tower
  scene: twins
  text: "make me a tower out of the yellow block, the small green block and red block 2"
  expect: {type: goal, literals: [["on", small green block, yellow block], ["on", red block 2, small green block]]}
  note: "no order stated: bottom first, as listed (conventions)"
- category: tower
  scene: twins
  text: "I'd like a four-block tower. red block 1 at the base, then the big green, then the small green, and the yellow one on top"
  expect: {type: goal, literals: [["on", big green block, red block 1], ["on", small green block, big green block], ["on", yellow block, small green block]]}
- category: tower
  scene: blocks
  text: "tower time: green first, then red, blue last"
  expect: {type: goal, literals: [["on", red block, green block], ["on", blue block, red block]]}
  note: "blue is already on red and is still listed"

# ---------------------------------------------------------------- conjunction
- category: conjunction
  scene: breakfast
  text: "grab the bowl and the apple and set them both on the tray"
  expect: {type: goal, literals: [["on", bowl, tray], ["on", apple, tray]]}
  note: "a pick of two objects followed by a destination is a goal with both placements"
- category: conjunction
  scene: kitchen
  text: "the cheezit goes in zone 2 and the glass goes on the left table"
  expect: {type: goal, literals: [["in", cheezit, zone 2], ["on", glass, left table]]}
- category: conjunction
  scene: twins
  text: "put red block 1 on red block 2 and the yellow block on the big green one"
  expect: {type: goal, literals: [["on", red block 1, red block 2], ["on", yellow block, big green block]]}
- category: conjunction
  scene: kitchen
  text: "both the sponge and the mustard onto the bottom shelf, please"
  expect: {type: goal, literals: [["on", sponge, bottom shelf], ["on", mustard, bottom shelf]]}

# ---------------------------------------------------------------- sequence
- category: sequence
  scene: blocks
  text: "first put the green block on the table, next put the yellow block on top of the blue one, and finally the red block on the yellow"
  expect: {type: goal, literals: [["on", green block, table], ["on", yellow block, blue block], ["on", red block, yellow block]]}
- category: sequence
  scene: kitchen
  text: "start by moving the glass into the dish area, after which the water bottle should go on the right table"
  expect: {type: goal, literals: [["in", glass, dish area], ["on", bottle, right table]]}
- category: sequence
  scene: twins
  text: "put the small green block on red block 1. then stack the yellow block on the small green one."
  expect: {type: goal, literals: [["on", small green block, red block 1], ["on", yellow block, small green block]]}
- category: sequence
  scene: breakfast
  text: "move the juice box to zone 3 first and then the mug onto the tray"
  expect: {type: goal, literals: [["in", juice box, zone 3], ["on", mug, tray]]}
- category: sequence
  scene: blocks
  text: "blue block on the table first, then red on top of the green"
  expect: {type: goal, literals: [["on", blue block, table], ["on", red block, green block]]}

# ---------------------------------------------------------------- declarative
- category: declarative
  scene: breakfast
  text: "my goal is for the apple to be in zone 3"
  expect: {type: goal, literals: [["in", apple, zone 3]]}
- category: declarative
  scene: kitchen
  text: "the cheezit should really be on the bottom shelf"
  expect: {type: goal, literals: [["on", cheezit, bottom shelf]]}
- category: declarative
  scene: twins
  text: "I'd love to see red block 2 on top of the small green one"
  expect: {type: goal, literals: [["on", red block 2, small green block]]}
- category: declarative
  scene: blocks
  text: "let's have the green block sitting on the red one"
  expect: {type: goal, literals: [["on", green block, red block]]}

# ---------------------------------------------------------------- quantifier
- category: quantifier
  scene: kitchen
  text: "take every item off the left table and put them all in the dish area"
  expect: {type: goal, literals: [["in", cheezit, dish area], ["in", pringles, dish area], ["in", bottle, dish area]]}
- category: quantifier
  scene: breakfast
  text: "put both fruits in zone 3"
  expect: {type: goal, literals: [["in", apple, zone 3], ["in", lemon, zone 3]]}
- category: quantifier
  scene: blocks
  text: "put the two blocks that are stacked on top of the others down on the table"
  expect: {type: goal, literals: [["on", green block, table], ["on", blue block, table]]}
  note: "green stands on yellow and blue on red"
- category: quantifier
  scene: kitchen
  text: "every object on the table on the right, onto the bottom shelf please"
  expect: {type: goal, literals: [["on", mustard, bottom shelf], ["on", glass, bottom shelf], ["on", sponge, bottom shelf]]}

# ---------------------------------------------------------------- category
- category: category
  scene: kitchen
  text: "put all the groceries on the top shelf"
  expect: {type: goal, literals: [["on", cheezit, top shelf], ["on", pringles, top shelf], ["on", mustard, top shelf]]}
- category: category
  scene: breakfast
  text: "the drinks go in zone 2"
  expect: {type: goal, literals: [["in", juice box, zone 2]]}
- category: category
  scene: kitchen
  text: "snacks into zone 1 please"
  expect: {type: goal, literals: [["in", cheezit, zone 1], ["in", pringles, zone 1]]}
- category: category
  scene: kitchen
  text: "could you move any food you see over to the right table"
  expect: {type: goal, literals: [["on", cheezit, right table], ["on", pringles, right table], ["on", mustard, right table]]}
  note: "the mustard is already on the right table and is still listed"
- category: category
  scene: breakfast
  text: "get all the fruit onto the tray"
  expect: {type: goal, literals: [["on", apple, tray], ["on", lemon, tray]]}
  note: "the lemon is already on the tray and is still listed"

# ---------------------------------------------------------------- reference
- category: reference
  scene: twins
  before: ["pick up the small green block"]
  text: "now stack it on red block 1"
  expect: {type: goal, literals: [["on", small green block, red block 1]]}
- category: reference
  scene: kitchen
  before: ["where's the cheezit?"]
  text: "right, I want it on the top shelf then"
  expect: {type: goal, literals: [["on", cheezit, top shelf]]}
- category: reference
  scene: twins
  before: ["put the green block on the yellow one", "the small one"]
  text: "sorry, I meant the other green block"
  expect: {type: goal, literals: [["on", big green block, yellow block]]}
- category: reference
  scene: breakfast
  text: "pick up the thing that's sitting on the tray"
  expect: {type: goal, literals: [[holding, lemon]]}
- category: reference
  scene: twins
  text: "put the third block from the right on red block 1"
  expect: {type: goal, literals: [["on", big green block, red block 1]]}
  note: "right to left (by y, largest first): red block 2 0.25, small green 0.05, big green 0.00, yellow -0.10, red block 1 -0.25"
- category: reference
  scene: blocks
  text: "grab the block the green one is sitting on"
  expect: {type: goal, literals: [[holding, yellow block]]}
- category: reference
  scene: twins
  text: "the biggest block - stack the yellow one on it"
  expect: {type: goal, literals: [["on", yellow block, big green block]]}
  note: "sizes: big green 0.065, red and yellow 0.05, small green 0.04"

# ---------------------------------------------------------------- spatial
- category: spatial
  scene: breakfast
  text: "grab the leftmost thing on the counter"
  expect: {type: goal, literals: [[holding, mug]]}
  note: "by y: mug -0.15, juice box -0.08, bowl 0.05, apple 0.12, sponge 0.20 (lemon 0.30 is on the tray)"
- category: spatial
  scene: kitchen
  text: "put the object furthest to the right in zone 2"
  expect: {type: goal, literals: [["in", glass, zone 2]]}
  note: "rightmost = largest y: glass 0.40, sponge 0.22, mustard 0.18, ..."
- category: spatial
  scene: twins
  text: "move the block at the very back onto the yellow block"
  expect: {type: goal, literals: [["on", big green block, yellow block]]}
  note: "back = smallest x: big green 0.40; the red blocks 0.50, small green and yellow 0.65"
- category: spatial
  scene: breakfast
  text: "the cup closest to the robot, put it in zone 3"
  expect: {type: goal, literals: [["in", bowl, zone 3]]}
  note: "cups: bowl 0.383 from the robot, mug 0.570"
- category: spatial
  scene: kitchen
  text: "take the snack on the left and stick it on the right table"
  expect: {type: goal, literals: [["on", pringles, right table]]}
  note: "snacks by y: pringles -0.40, cheezit -0.22"
- category: spatial
  scene: twins
  text: "of the two red blocks, grab the one further right"
  expect: {type: goal, literals: [[holding, red block 2]]}
  note: "red block 2 y=0.25, red block 1 y=-0.25"
- category: spatial
  scene: blocks
  text: "pick up the block at the bottom of the left-hand stack"
  expect: {type: goal, literals: [[holding, yellow block]]}
  note: "left stack (y=-0.20): green on yellow; right stack (y=0.15): blue on red"

# ---------------------------------------------------------------- clarify
- category: clarify
  scene: twins
  text: "pop the green block onto red block 2, will you"
  expect: {type: clarify, candidates: [big green block, small green block]}
- category: clarify
  scene: twins
  before: ["pop the green block onto red block 2, will you"]
  text: "the bigger one"
  expect: {type: goal, literals: [["on", big green block, red block 2]]}
- category: clarify
  scene: kitchen
  text: "the pringles go on the shelf"
  expect: {type: clarify, candidates: [top shelf, bottom shelf]}
- category: clarify
  scene: kitchen
  before: ["the pringles go on the shelf"]
  text: "top"
  expect: {type: goal, literals: [["on", pringles, top shelf]]}
- category: clarify
  scene: breakfast
  text: "move the cup to zone 2"
  expect: {type: clarify, candidates: [mug, bowl]}
  note: "mug and bowl are both of kind cup"
- category: clarify
  scene: breakfast
  before: ["move the cup to zone 2"]
  text: "the blue one"
  expect: {type: goal, literals: [["in", bowl, zone 2]]}
- category: clarify
  scene: kitchen
  text: "give the table a wipe"
  expect: {type: clarify, candidates: [left table, right table]}
- category: clarify
  scene: kitchen
  before: ["give the table a wipe"]
  text: "the right-hand one"
  expect: {type: actions, actions: [[pick, sponge], [wipe, right table]]}

# ---------------------------------------------------------------- actions
- category: actions
  scene: breakfast
  text: "pour a bit of juice into the bowl"
  expect: {type: actions, actions: [[pick, juice box], [pour, bowl], [place, counter]]}
- category: actions
  scene: kitchen
  text: "scrub the left table with the sponge"
  expect: {type: actions, actions: [[pick, sponge], [wipe, left table]]}
- category: actions
  scene: blocks
  text: "back to the ready position please"
  expect: {type: actions, actions: [[ready]]}
- category: actions
  scene: kitchen
  text: "close the gripper"
  expect: {type: actions, actions: [[close_hand]]}
- category: actions
  scene: kitchen
  text: "put the pringles on the right table, then put the sponge on the left table, then wave"
  expect: {type: actions, actions: [[achieve, "on(pringles, right table)"], [achieve, "on(sponge, left table)"], [wave]]}
- category: actions
  scene: breakfast
  text: "wave hello and then put the mug in zone 2"
  expect: {type: actions, actions: [[wave], [achieve, "in(mug, zone 2)"]]}
- category: actions
  scene: breakfast
  text: "pour the juice into the mug, then put the bowl on the tray"
  expect: {type: actions, actions: [[pick, juice box], [pour, mug], [place, counter], [achieve, "on(bowl, tray)"]]}
  note: "'the juice' names the juice box (alias); it stands on the counter now"

# ---------------------------------------------------------------- stop
- category: stop
  scene: kitchen
  text: "stop stop stop!"
  expect: {type: stop}
- category: stop
  scene: breakfast
  before: ["pour juice into the mug"]
  text: "wait, no, stop that"
  expect: {type: stop}
- category: stop
  scene: twins
  text: "hold on a sec!"
  expect: {type: stop}
- category: stop
  scene: blocks
  text: "abort!"
  expect: {type: stop}

# ---------------------------------------------------------------- query
- category: query
  scene: blocks
  text: "what's sitting on top of the yellow block?"
  expect: {type: query, question: "on", subject: yellow block}
- category: query
  scene: kitchen
  text: "can you tell me where the cheezit is?"
  expect: {type: query, question: where, subject: cheezit}
- category: query
  scene: breakfast
  text: "are you holding anything right now?"
  expect: {type: query, question: holding, subject: null}
- category: query
  scene: twins
  text: "so, what do you see?"
  expect: {type: query, question: see, subject: null}
- category: query
  scene: kitchen
  text: "what rules have I set up so far?"
  expect: {type: query, question: rules, subject: null}

# ---------------------------------------------------------------- rule_admin
- category: rule_admin
  scene: kitchen
  text: "delete rule number four"
  expect: {type: rule_admin, op: remove, rule: "4", value: null}
- category: rule_admin
  scene: twins
  text: "switch rule one back on"
  expect: {type: rule_admin, op: enable, rule: "1", value: null}
- category: rule_admin
  scene: kitchen
  text: "send the third rule to the end of the list"
  expect: {type: rule_admin, op: move, rule: "3", value: bottom}
- category: rule_admin
  scene: breakfast
  text: "change the name of rule three to juice time"
  expect: {type: rule_admin, op: rename, rule: "3", value: juice time}
- category: rule_admin
  scene: kitchen
  text: "scrap the wipe rule"
  expect: {type: rule_admin, op: remove, rule: wipe, value: null}
- category: rule_admin
  scene: breakfast
  text: "turn all the rules off"
  expect: {type: rule_admin, op: disable, rule: all, value: null}

# ---------------------------------------------------------------- approval
- category: approval
  scene: breakfast
  before: ["every morning at 7 put the bowl on the tray"]
  text: "sounds perfect"
  expect: {type: approval, answer: "yes"}
- category: approval
  scene: kitchen
  before: ["when the glass is in zone 2 move it to the dish area"]
  text: "yeah, go for it"
  expect: {type: approval, answer: "yes"}
- category: approval
  scene: twins
  before: ["wave at me every 30 seconds"]
  text: "no thanks, forget it"
  expect: {type: approval, answer: "no"}
- category: approval
  scene: breakfast
  before: ["if the apple stays in zone 3 for a minute put it on the tray"]
  text: "almost, but it should go in zone 1 rather than on the tray"
  expect: {type: approval, answer: feedback}
- category: approval
  scene: kitchen
  before: ["in ten minutes wipe the left table"]
  text: "make it the right table"
  expect: {type: approval, answer: feedback}

# ---------------------------------------------------------------- error
- category: error
  scene: breakfast
  text: "could you fetch me the banana"
  expect: {error: UNKNOWN_OBJECT}
- category: error
  scene: breakfast
  text: "I want the cereal bowl up on the top shelf"
  expect: {error: UNKNOWN_PLACE}
  note: "breakfast has no shelf"
- category: error
  scene: blocks
  text: "move the red block onto the windowsill"
  expect: {error: UNKNOWN_PLACE}
- category: error
  scene: kitchen
  text: "could the water bottle sit on top of the bottle?"
  expect: {error: SAME_OBJECT}
  note: "'water bottle' is an alias of the object bottle: the same object"
- category: error
  scene: twins
  text: "my cat knocked a plant off the windowsill yesterday"
  expect: {error: NOT_UNDERSTOOD}
- category: error
  scene: twins
  text: "grab both red blocks"
  expect: {error: ONE_AT_A_TIME}
  note: "the hand holds one thing"
- category: error
  scene: breakfast
  text: "can you pick up the apple and the lemon at the same time?"
  expect: {error: ONE_AT_A_TIME}
  note: "the hand holds one thing"

# ================================================================ rules
# ---------------------------------------------------------------- rule_zone
- category: rule_zone
  scene: kitchen
  text: "the moment the pringles hit zone 1, shift them onto the right table"
  expect: {type: rule_draft, trigger: {class: zone, where: zone 1, what: pringles, category: null}, actions: [[pick, pringles], [place, right table]]}
- category: rule_zone
  scene: breakfast
  text: "could you set up a rule so that the mug goes on the tray whenever I put it in zone 2"
  expect: {type: rule_draft, trigger: {class: zone, where: zone 2, what: mug, category: null}, actions: [[pick, mug], [place, tray]]}
- category: rule_zone
  scene: kitchen
  text: "new rule: whenever the glass turns up in zone 1, take it to the dish area"
  expect: {type: rule_draft, trigger: {class: zone, where: zone 1, what: glass, category: null}, actions: [[pick, glass], [place, dish area]]}
- category: rule_zone
  scene: breakfast
  text: "if you ever spot the apple in zone 3, wave to me"
  expect: {type: rule_draft, trigger: {class: zone, where: zone 3, what: apple, category: null}, actions: [[wave]]}
- category: rule_zone
  scene: kitchen
  text: "each and every time an object appears in zone 2, put it onto the top shelf"
  expect: {type: rule_draft, trigger: {class: zone, where: zone 2, what: null, category: null}, actions: [[pick, it], [place, top shelf]]}
- category: rule_zone
  scene: blocks
  text: "if someone sets the green block down on the table, stack it back on the yellow one"
  expect: {type: rule_draft, trigger: {class: zone, where: table, what: green block, category: null}, actions: [[pick, green block], [place, yellow block]]}
- category: rule_zone
  scene: breakfast
  text: "I want you to move fruit to the tray any time it shows up in zone 2"
  expect: {type: rule_draft, trigger: {class: zone, where: zone 2, what: null, category: fruit}, actions: [[pick, it], [place, tray]]}
- category: rule_zone
  scene: kitchen
  text: "when there's a snack in the dish area, wave and then put it on the left table"
  expect: {type: rule_draft, trigger: {class: zone, where: dish area, what: null, category: snacks}, actions: [[wave], [pick, it], [place, left table]]}
- category: rule_zone
  scene: breakfast
  text: "once the bowl is in zone 1, wipe down the tray"
  expect: {type: rule_draft, trigger: {class: zone, where: zone 1, what: bowl, category: null}, actions: [[pick, sponge], [wipe, tray]]}
- category: rule_zone
  scene: kitchen
  text: "if any groceries get dumped in zone 1, put them on the bottom shelf"
  expect: {type: rule_draft, trigger: {class: zone, where: zone 1, what: null, category: groceries}, actions: [[pick, it], [place, bottom shelf]]}
- category: rule_zone
  scene: breakfast
  text: "I'd like the counter wiped whenever the sponge gets put in zone 3"
  expect: {type: rule_draft, trigger: {class: zone, where: zone 3, what: sponge, category: null}, actions: [[pick, sponge], [wipe, counter]]}
- category: rule_zone
  scene: kitchen
  text: "if the water bottle is put on the right table, bring it back to the left one"
  expect: {type: rule_draft, trigger: {class: zone, where: right table, what: bottle, category: null}, actions: [[pick, bottle], [place, left table]]}
- category: rule_zone
  scene: breakfast
  text: "move cups to zone 1 whenever they land in zone 3"
  expect: {type: rule_draft, trigger: {class: zone, where: zone 3, what: null, category: cup}, actions: [[pick, it], [place, zone 1]]}
  note: "a kind as the category (conventions: 'a kind: block, cup...')"
- category: rule_zone
  scene: kitchen
  text: "when the mustard gets placed on the top shelf, put it on the bottom shelf instead"
  expect: {type: rule_draft, trigger: {class: zone, where: top shelf, what: mustard, category: null}, actions: [[pick, mustard], [place, bottom shelf]]}
- category: rule_zone
  scene: breakfast
  text: "hello baxter, here's a rule for you: if something is put on the tray, move it to zone 2"
  expect: {type: rule_draft, trigger: {class: zone, where: tray, what: null, category: null}, actions: [[pick, it], [place, zone 2]]}
- category: rule_zone
  scene: kitchen
  text: "if you see anything in zone 1 give me a little wave"
  expect: {type: rule_draft, trigger: {class: zone, where: zone 1, what: null, category: null}, actions: [[wave]]}
- category: rule_zone
  scene: breakfast
  text: "the second the lemon lands in zone 1, move it over to zone 3"
  expect: {type: rule_draft, trigger: {class: zone, where: zone 1, what: lemon, category: null}, actions: [[pick, lemon], [place, zone 3]]}
- category: rule_zone
  scene: breakfast
  text: "whenever a piece of fruit rolls into zone 2, pop it on the tray and say hi"
  expect: {type: rule_draft, trigger: {class: zone, where: zone 2, what: null, category: fruit}, actions: [[pick, it], [place, tray], [wave]]}

# ---------------------------------------------------------------- rule_zone_time
- category: rule_zone_time
  scene: kitchen
  text: "if the glass hangs around in zone 2 for more than forty seconds, put it in the dish area"
  expect: {type: rule_draft, trigger: {class: zone_time, where: zone 2, seconds: 40, what: glass, category: null}, actions: [[pick, glass], [place, dish area]]}
- category: rule_zone_time
  scene: breakfast
  text: "should the mug be left sitting in zone 3 for three minutes, bring it back to the counter"
  expect: {type: rule_draft, trigger: {class: zone_time, where: zone 3, seconds: 180, what: mug, category: null}, actions: [[pick, mug], [place, counter]]}
- category: rule_zone_time
  scene: kitchen
  text: "once the cheezit has spent two whole minutes in zone 1, give a wave"
  expect: {type: rule_draft, trigger: {class: zone_time, where: zone 1, seconds: 120, what: cheezit, category: null}, actions: [[wave]]}
- category: rule_zone_time
  scene: breakfast
  text: "anything that lingers on the tray longer than 10 minutes, move it to zone 1"
  expect: {type: rule_draft, trigger: {class: zone_time, where: tray, seconds: 600, what: null, category: null}, actions: [[pick, it], [place, zone 1]]}
- category: rule_zone_time
  scene: kitchen
  text: "I want snacks that have been sitting in zone 2 for 25 seconds moved to the bottom shelf"
  expect: {type: rule_draft, trigger: {class: zone_time, where: zone 2, seconds: 25, what: null, category: snacks}, actions: [[pick, it], [place, bottom shelf]]}
- category: rule_zone_time
  scene: breakfast
  text: "when the apple's in zone 2, give it 20 seconds, then move it onto the tray"
  expect: {type: rule_draft, trigger: {class: zone_time, where: zone 2, seconds: 20, what: apple, category: null}, actions: [[pick, apple], [place, tray]]}
- category: rule_zone_time
  scene: kitchen
  text: "when the sponge has been lying in the dish area for 3 minutes, clean the right table with it"
  expect: {type: rule_draft, trigger: {class: zone_time, where: dish area, seconds: 180, what: sponge, category: null}, actions: [[pick, sponge], [wipe, right table]]}
- category: rule_zone_time
  scene: breakfast
  text: "if fruit stays put in zone 3 for a full minute, say hi"
  expect: {type: rule_draft, trigger: {class: zone_time, where: zone 3, seconds: 60, what: null, category: fruit}, actions: [[wave]]}
- category: rule_zone_time
  scene: blocks
  text: "whenever the blue block has been sitting on the table half a minute, stack it back on top of the red block"
  expect: {type: rule_draft, trigger: {class: zone_time, where: table, seconds: 30, what: blue block, category: null}, actions: [[pick, blue block], [place, red block]]}
- category: rule_zone_time
  scene: kitchen
  text: "whenever the pringles sit in zone 1 for a quarter hour or more, move them to the top shelf"
  expect: {type: rule_draft, trigger: {class: zone_time, where: zone 1, seconds: 900, what: pringles, category: null}, actions: [[pick, pringles], [place, top shelf]]}
- category: rule_zone_time
  scene: breakfast
  text: "if the bowl has been on the tray for 45 secs, pop it into zone 1"
  expect: {type: rule_draft, trigger: {class: zone_time, where: tray, seconds: 45, what: bowl, category: null}, actions: [[pick, bowl], [place, zone 1]]}
- category: rule_zone_time
  scene: kitchen
  text: "hey baxter, when any food has stayed in zone 2 for one and a half minutes, put it on the left table"
  expect: {type: rule_draft, trigger: {class: zone_time, where: zone 2, seconds: 90, what: null, category: food}, actions: [[pick, it], [place, left table]]}
- category: rule_zone_time
  scene: twins
  text: "when the yellow block sits on the table for 10 seconds, stack it on red block 1"
  expect: {type: rule_draft, trigger: {class: zone_time, where: table, seconds: 10, what: yellow block, category: null}, actions: [[pick, yellow block], [place, red block 1]]}
- category: rule_zone_time
  scene: breakfast
  text: "if the sponge is in zone 1 for longer than 5 minutes, wipe the counter"
  expect: {type: rule_draft, trigger: {class: zone_time, where: zone 1, seconds: 300, what: sponge, category: null}, actions: [[pick, sponge], [wipe, counter]]}
- category: rule_zone_time
  scene: kitchen
  text: "objects that stay in zone 2 for eight seconds should be moved over to zone 1"
  expect: {type: rule_draft, trigger: {class: zone_time, where: zone 2, seconds: 8, what: null, category: null}, actions: [[pick, it], [place, zone 1]]}
- category: rule_zone_time
  scene: breakfast
  text: "if the mug is sitting in zone 1 and it's still there 12 seconds later, wave"
  expect: {type: rule_draft, trigger: {class: zone_time, where: zone 1, seconds: 12, what: mug, category: null}, actions: [[wave]]}
- category: rule_zone_time
  scene: kitchen
  text: "as soon as a cup has been in zone 2 for a whole minute, take it to the dish area"
  expect: {type: rule_draft, trigger: {class: zone_time, where: zone 2, seconds: 60, what: null, category: cup}, actions: [[pick, it], [place, dish area]]}
  note: "'a cup' is the kind (the glass is kitchen's only cup, but the person names the kind)"
- category: rule_zone_time
  scene: twins
  text: "if red block 2 remains on the table for an hour, put it on the big green block"
  expect: {type: rule_draft, trigger: {class: zone_time, where: table, seconds: 3600, what: red block 2, category: null}, actions: [[pick, red block 2], [place, big green block]]}

# ---------------------------------------------------------------- rule_time
- category: rule_time
  scene: blocks
  text: "set a timer for three minutes, and when it goes off put the blue block on the yellow block"
  expect: {type: rule_draft, trigger: {class: time, after_s: 180}, actions: [[pick, blue block], [place, yellow block]]}
- category: rule_time
  scene: kitchen
  text: "in twenty-five minutes I'd like the glass moved to the dish area"
  expect: {type: rule_draft, trigger: {class: time, after_s: 1500}, actions: [[pick, glass], [place, dish area]]}
- category: rule_time
  scene: breakfast
  text: "pour juice into the bowl in 4 minutes"
  expect: {type: rule_draft, trigger: {class: time, after_s: 240}, actions: [[pick, juice box], [pour, bowl], [place, counter]]}
- category: rule_time
  scene: twins
  text: "after a delay of 8 seconds put the yellow block on the big green block"
  expect: {type: rule_draft, trigger: {class: time, after_s: 8}, actions: [[pick, yellow block], [place, big green block]]}
- category: rule_time
  scene: kitchen
  text: "in two and a half hours, wipe the left table down"
  expect: {type: rule_draft, trigger: {class: time, after_s: 9000}, actions: [[pick, sponge], [wipe, left table]]}
- category: rule_time
  scene: breakfast
  text: "when 10 minutes are up, put the mug in zone 1"
  expect: {type: rule_draft, trigger: {class: time, after_s: 600}, actions: [[pick, mug], [place, zone 1]]}
- category: rule_time
  scene: kitchen
  text: "hey fetch, let's wait six minutes, then move the pringles to zone 2"
  expect: {type: rule_draft, trigger: {class: time, after_s: 360}, actions: [[pick, pringles], [place, zone 2]]}
- category: rule_time
  scene: twins
  text: "give me a wave in 15 seconds"
  expect: {type: rule_draft, trigger: {class: time, after_s: 15}, actions: [[wave]]}
- category: rule_time
  scene: breakfast
  text: "after a quarter of an hour has gone by, put whatever's in zone 3 on the tray"
  expect: {type: rule_draft, trigger: {class: time, after_s: 900}, actions: [[pick, it], [place, tray]]}
- category: rule_time
  scene: kitchen
  text: "put the mustard on the top shelf, but not until 90 seconds from now"
  expect: {type: rule_draft, trigger: {class: time, after_s: 90}, actions: [[pick, mustard], [place, top shelf]]}
- category: rule_time
  scene: blocks
  text: "in exactly 1 minute, take the green block and put it on the blue one"
  expect: {type: rule_draft, trigger: {class: time, after_s: 60}, actions: [[pick, green block], [place, blue block]]}
- category: rule_time
  scene: breakfast
  text: "in 20 min, give the counter a wipe"
  expect: {type: rule_draft, trigger: {class: time, after_s: 1200}, actions: [[pick, sponge], [wipe, counter]]}
- category: rule_time
  scene: kitchen
  text: "do a wave after a three second pause"
  expect: {type: rule_draft, trigger: {class: time, after_s: 3}, actions: [[wave]]}
- category: rule_time
  scene: twins
  text: "delay five minutes, then put the small green block on red block 2"
  expect: {type: rule_draft, trigger: {class: time, after_s: 300}, actions: [[pick, small green block], [place, red block 2]]}
- category: rule_time
  scene: breakfast
  text: "the bowl should go to zone 2 in 90 minutes"
  expect: {type: rule_draft, trigger: {class: time, after_s: 5400}, actions: [[pick, bowl], [place, zone 2]]}
- category: rule_time
  scene: kitchen
  text: "after 100 seconds pour some water in the glass"
  expect: {type: rule_draft, trigger: {class: time, after_s: 100}, actions: [[pick, bottle], [pour, glass], [place, left table]]}
- category: rule_time
  scene: blocks
  text: "in 2 minutes and 30 seconds put the red block on the yellow block"
  expect: {type: rule_draft, trigger: {class: time, after_s: 150}, actions: [[pick, red block], [place, yellow block]]}
- category: rule_time
  scene: kitchen
  text: "in an hour and fifteen minutes, take anything in zone 2 to the top shelf"
  expect: {type: rule_draft, trigger: {class: time, after_s: 4500}, actions: [[pick, it], [place, top shelf]]}

# ---------------------------------------------------------------- rule_periodic
- category: rule_periodic
  scene: kitchen
  text: "every 4 minutes check zone 1 and move whatever's there to the bottom shelf"
  expect: {type: rule_draft, trigger: {class: time, every_s: 240}, actions: [[pick, it], [place, bottom shelf]]}
- category: rule_periodic
  scene: breakfast
  text: "keep wiping the tray every 40 minutes"
  expect: {type: rule_draft, trigger: {class: time, every_s: 2400}, actions: [[pick, sponge], [wipe, tray]]}
- category: rule_periodic
  scene: twins
  text: "wave over and over, every 20 seconds"
  expect: {type: rule_draft, trigger: {class: time, every_s: 20}, actions: [[wave]]}
- category: rule_periodic
  scene: blocks
  text: "put the green block on the red block once every 3 minutes"
  expect: {type: rule_draft, trigger: {class: time, every_s: 180}, actions: [[pick, green block], [place, red block]]}
- category: rule_periodic
  scene: kitchen
  text: "each quarter of an hour, wipe down the left table"
  expect: {type: rule_draft, trigger: {class: time, every_s: 900}, actions: [[pick, sponge], [wipe, left table]]}
- category: rule_periodic
  scene: breakfast
  text: "pour some juice from the juice box into the bowl every six hours"
  expect: {type: rule_draft, trigger: {class: time, every_s: 21600}, actions: [[pick, juice box], [pour, bowl], [place, counter]]}
- category: rule_periodic
  scene: kitchen
  text: "the glass needs to go into the dish area every thirty minutes"
  expect: {type: rule_draft, trigger: {class: time, every_s: 1800}, actions: [[pick, glass], [place, dish area]]}
- category: rule_periodic
  scene: breakfast
  text: "at 12 minute intervals, anything sitting in zone 3 should be moved back on the counter"
  expect: {type: rule_draft, trigger: {class: time, every_s: 720}, actions: [[pick, it], [place, counter]]}
- category: rule_periodic
  scene: twins
  text: "I want you to stack the yellow block on the small green one every minute and a half"
  expect: {type: rule_draft, trigger: {class: time, every_s: 90}, actions: [[pick, yellow block], [place, small green block]]}
- category: rule_periodic
  scene: kitchen
  text: "give a little wave every two and a half minutes"
  expect: {type: rule_draft, trigger: {class: time, every_s: 150}, actions: [[wave]]}
- category: rule_periodic
  scene: blocks
  text: "repeat this every 10 minutes: put the blue block on the table"
  expect: {type: rule_draft, trigger: {class: time, every_s: 600}, actions: [[pick, blue block], [place, table]]}
- category: rule_periodic
  scene: breakfast
  text: "every hour and a half, wipe the worktop"
  expect: {type: rule_draft, trigger: {class: time, every_s: 5400}, actions: [[pick, sponge], [wipe, counter]]}
- category: rule_periodic
  scene: kitchen
  text: "every 8 minutes pour some water into the glass"
  expect: {type: rule_draft, trigger: {class: time, every_s: 480}, actions: [[pick, bottle], [pour, glass], [place, left table]]}
- category: rule_periodic
  scene: twins
  text: "every 4 hours put red block 2 on red block 1"
  expect: {type: rule_draft, trigger: {class: time, every_s: 14400}, actions: [[pick, red block 2], [place, red block 1]]}
- category: rule_periodic
  scene: breakfast
  text: "once every 15 seconds, say hello"
  expect: {type: rule_draft, trigger: {class: time, every_s: 15}, actions: [[wave]]}
- category: rule_periodic
  scene: kitchen
  text: "move the pringles onto the top shelf every 50 seconds"
  expect: {type: rule_draft, trigger: {class: time, every_s: 50}, actions: [[pick, pringles], [place, top shelf]]}
- category: rule_periodic
  scene: breakfast
  text: "periodically - every 25 minutes - put the bowl in zone 2"
  expect: {type: rule_draft, trigger: {class: time, every_s: 1500}, actions: [[pick, bowl], [place, zone 2]]}
- category: rule_periodic
  scene: kitchen
  text: "every single minute, take anything from the dish area and put it on the left table"
  expect: {type: rule_draft, trigger: {class: time, every_s: 60}, actions: [[pick, it], [place, left table]]}

# ---------------------------------------------------------------- rule_time_of_day
- category: rule_time_of_day
  scene: breakfast
  text: "at 7:05 a.m. from monday to friday pour juice into the mug"
  expect: {type: rule_draft, trigger: {class: time, at: "07:05", weekdays: [mon, tue, wed, thu, fri]}, actions: [[pick, juice box], [pour, mug], [place, counter]]}
- category: rule_time_of_day
  scene: kitchen
  text: "sundays, 11:15 in the morning: wipe the right table"
  expect: {type: rule_draft, trigger: {class: time, at: "11:15", weekdays: [sun]}, actions: [[pick, sponge], [wipe, right table]]}
- category: rule_time_of_day
  scene: blocks
  text: "put the green block on the table, every night at 20:45"
  expect: {type: rule_draft, trigger: {class: time, at: "20:45", weekdays: []}, actions: [[pick, green block], [place, table]]}
- category: rule_time_of_day
  scene: twins
  text: "on thursdays at a quarter past two in the afternoon, wave"
  expect: {type: rule_draft, trigger: {class: time, at: "14:15", weekdays: [thu]}, actions: [[wave]]}
- category: rule_time_of_day
  scene: breakfast
  text: "each weekday at 6 a.m. sharp put the bowl in zone 1"
  expect: {type: rule_draft, trigger: {class: time, at: "06:00", weekdays: [mon, tue, wed, thu, fri]}, actions: [[pick, bowl], [place, zone 1]]}
- category: rule_time_of_day
  scene: kitchen
  text: "at 9 pm on fridays and saturdays put the cheezit on the top shelf"
  expect: {type: rule_draft, trigger: {class: time, at: "21:00", weekdays: [fri, sat]}, actions: [[pick, cheezit], [place, top shelf]]}
- category: rule_time_of_day
  scene: breakfast
  text: "clean the tray at twenty to seven each evening"
  expect: {type: rule_draft, trigger: {class: time, at: "18:40", weekdays: []}, actions: [[pick, sponge], [wipe, tray]]}
- category: rule_time_of_day
  scene: kitchen
  text: "at 8:30 in the morning, every day, move whatever is in the dish area to the bottom shelf"
  expect: {type: rule_draft, trigger: {class: time, at: "08:30", weekdays: []}, actions: [[pick, it], [place, bottom shelf]]}
- category: rule_time_of_day
  scene: twins
  text: "saturdays at 12:00, stack the big green block on the yellow block"
  expect: {type: rule_draft, trigger: {class: time, at: "12:00", weekdays: [sat]}, actions: [[pick, big green block], [place, yellow block]]}
- category: rule_time_of_day
  scene: breakfast
  text: "at half past midnight wipe the counter"
  expect: {type: rule_draft, trigger: {class: time, at: "00:30", weekdays: []}, actions: [[pick, sponge], [wipe, counter]]}
- category: rule_time_of_day
  scene: kitchen
  text: "every day at 4:45 in the afternoon, pour water into the glass"
  expect: {type: rule_draft, trigger: {class: time, at: "16:45", weekdays: []}, actions: [[pick, bottle], [pour, glass], [place, left table]]}
- category: rule_time_of_day
  scene: blocks
  text: "hey fetch, mondays and tuesdays at 10 in the morning, give me a wave"
  expect: {type: rule_draft, trigger: {class: time, at: "10:00", weekdays: [mon, tue]}, actions: [[wave]]}
- category: rule_time_of_day
  scene: breakfast
  text: "when it's 7:50 am on weekends, put the mug on the tray"
  expect: {type: rule_draft, trigger: {class: time, at: "07:50", weekdays: [sat, sun]}, actions: [[pick, mug], [place, tray]]}
- category: rule_time_of_day
  scene: kitchen
  text: "I'd like the glass on the top shelf at 23:15 daily"
  expect: {type: rule_draft, trigger: {class: time, at: "23:15", weekdays: []}, actions: [[pick, glass], [place, top shelf]]}
- category: rule_time_of_day
  scene: twins
  text: "tonight at 10:30 put red block 1 on the small green block"
  expect: {type: rule_draft, trigger: {class: time, at: "22:30", weekdays: []}, actions: [[pick, red block 1], [place, small green block]]}
  note: "'tonight at 9' -> 21:00, every day (conventions)"
- category: rule_time_of_day
  scene: breakfast
  text: "at 5 past 8 in the morning on wednesdays and fridays move the apple into zone 3"
  expect: {type: rule_draft, trigger: {class: time, at: "08:05", weekdays: [wed, fri]}, actions: [[pick, apple], [place, zone 3]]}
- category: rule_time_of_day
  scene: kitchen
  text: "put the mustard in zone 2 at 1:30 in the afternoon every weekday"
  expect: {type: rule_draft, trigger: {class: time, at: "13:30", weekdays: [mon, tue, wed, thu, fri]}, actions: [[pick, mustard], [place, zone 2]]}
- category: rule_time_of_day
  scene: blocks
  text: "at 6 o'clock in the evening on sundays, stack the red block on the green block"
  expect: {type: rule_draft, trigger: {class: time, at: "18:00", weekdays: [sun]}, actions: [[pick, red block], [place, green block]]}
