# The `heldout` language corpus: 200 commands over examples/scenes/, written from situations
# on 2026-12-24 by a writer who never read the parser, following
# tests/language/unseen-conventions.md; frozen: never edit an expectation to match the
# parser's output without a `note:` beside it that says why.
#
# Tuning used only the even entries (the 1st, 3rd, ...: `corpus.heldout_half(..., tuned=True)`);
# the odd ones are the held-out half, never looked at while changing the parser.
#
# Spatial expectations were computed from the scene coordinates (person at x=1.2 facing the
# robot, person's left = -y; front/closest = largest x, back/far = smallest x; "nearest to
# you" = nearest the robot at the origin; next to = within 15 cm horizontally).

# ---------------------------------------------------------------- stack
- category: stack
  scene: blocks
  text: "hey fetch, could you stack the green block on top of the blue one?"
  expect: {type: goal, literals: [["on", green block, blue block]]}
- category: stack
  scene: blocks
  text: "yellow on red please"
  expect: {type: goal, literals: [["on", yellow block, red block]]}
- category: stack
  scene: kitchen
  text: "place the red box on top of the pringles"
  expect: {type: goal, literals: [["on", cheezit, pringles]]}
- category: stack
  scene: twins
  text: "um, okay so the yellow block, put it on the small green block"
  expect: {type: goal, literals: [["on", yellow block, small green block]]}

# ---------------------------------------------------------------- place
- category: place
  scene: kitchen
  text: "hello baxter, please put the water bottle on the bottom shelf"
  expect: {type: goal, literals: [["on", bottle, bottom shelf]]}
- category: place
  scene: breakfast
  text: "stick the apple on the tray for me"
  expect: {type: goal, literals: [["on", apple, tray]]}
- category: place
  scene: breakfast
  text: "Set the juice carton down on the tray."
  expect: {type: goal, literals: [["on", juice box, tray]]}
- category: place
  scene: kitchen
  text: "take the pringles and put them on the table on the right"
  expect: {type: goal, literals: [["on", pringles, right table]]}
- category: place
  scene: breakfast
  text: "put the mug on the counter, no wait, on the tray"
  expect: {type: goal, literals: [["on", mug, tray]]}
  note: "a correction: the later destination replaces the one said first"

# ---------------------------------------------------------------- zone
- category: zone
  scene: breakfast
  text: "move the bowl to zone three"
  expect: {type: goal, literals: [["in", bowl, zone 3]]}
- category: zone
  scene: kitchen
  text: "put the pringles on zone 1"
  expect: {type: goal, literals: [["in", pringles, zone 1]]}
  note: "'on zone 1' is still `in` (conventions)"
- category: zone
  scene: kitchen
  text: "pop the glass in the dish area when you get a chance"
  expect: {type: goal, literals: [["in", glass, dish area]]}
  note: "'when you get a chance' is politeness, not a rule trigger"
- category: zone
  scene: breakfast
  text: "hey fetch, apple in zone 1, thanks"
  expect: {type: goal, literals: [["in", apple, zone 1]]}

# ---------------------------------------------------------------- pick
- category: pick
  scene: kitchen
  text: "can you pick the sponge up?"
  expect: {type: goal, literals: [[holding, sponge]]}
- category: pick
  scene: kitchen
  text: "I'd like you to take the mustard"
  expect: {type: goal, literals: [[holding, mustard]]}
- category: pick
  scene: blocks
  text: "hold the blue block for me, would you"
  expect: {type: goal, literals: [[holding, blue block]]}
  note: "'hold X' is a pick, not 'hold on' (stop)"
- category: pick
  scene: breakfast
  text: "okay so, um, get the coffee mug"
  expect: {type: goal, literals: [[holding, mug]]}

# ---------------------------------------------------------------- put_down
- category: put_down
  scene: blocks
  before: ["pick up the green block"]
  text: "ok put it down"
  expect: {type: goal, literals: [["on", green block, table]]}
- category: put_down
  scene: breakfast
  before: ["grab the apple"]
  text: "now drop it"
  expect: {type: goal, literals: [["on", apple, counter]]}
- category: put_down
  scene: twins
  before: ["lift the big green block"]
  text: "you can set it down now"
  expect: {type: goal, literals: [["on", big green block, table]]}
- category: put_down
  scene: breakfast
  before: ["pick up the cereal bowl"]
  text: "put the bowl down please"
  expect: {type: goal, literals: [["on", bowl, counter]]}

# ---------------------------------------------------------------- unstack
- category: unstack
  scene: blocks
  text: "unstack the green block"
  expect: {type: goal, literals: [[not, "on", green block, yellow block]]}
- category: unstack
  scene: blocks
  text: "take the blue block off the red one"
  expect: {type: goal, literals: [[not, "on", blue block, red block]]}
- category: unstack
  scene: blocks
  text: "could you get the green one off of the yellow block please"
  expect: {type: goal, literals: [[not, "on", green block, yellow block]]}
- category: unstack
  scene: blocks
  text: "hello baxter, could you unstack the blue block from the red one?"
  expect: {type: goal, literals: [[not, "on", blue block, red block]]}

# ---------------------------------------------------------------- clear
- category: clear
  scene: blocks
  text: "clear off the top of the red block"
  expect: {type: goal, literals: [[clear, red block]]}
- category: clear
  scene: kitchen
  text: "clear the left table off"
  expect: {type: goal, literals: [[not, "on", cheezit, left table], [not, "on", pringles, left table], [not, "on", bottle, left table]]}
- category: clear
  scene: kitchen
  text: "I need the table on the right cleared"
  expect: {type: goal, literals: [[not, "on", mustard, right table], [not, "on", glass, right table], [not, "on", sponge, right table]]}
  note: "the dish area is a place on the right table, not an object"
- category: clear
  scene: breakfast
  text: "can you clear the tray"
  expect: {type: goal, literals: [[not, "on", lemon, tray]]}

# ---------------------------------------------------------------- tower
- category: tower
  scene: blocks
  text: "make a stack with red at the bottom, then green, then yellow on top"
  expect: {type: goal, literals: [["on", green block, red block], ["on", yellow block, green block]]}
- category: tower
  scene: twins
  text: "I want a tower: big green block first, the small green one on that, and the yellow block on top"
  expect: {type: goal, literals: [["on", small green block, big green block], ["on", yellow block, small green block]]}
- category: tower
  scene: twins
  text: "build a three block tower out of red block 1, red block 2 and the yellow block, with the yellow one on top"
  expect: {type: goal, literals: [["on", red block 2, red block 1], ["on", yellow block, red block 2]]}
- category: tower
  scene: blocks
  text: "stack all four into a single tower - yellow on the bottom, then blue, then red, and green at the very top"
  expect: {type: goal, literals: [["on", blue block, yellow block], ["on", red block, blue block], ["on", green block, red block]]}

# ---------------------------------------------------------------- conjunction
- category: conjunction
  scene: breakfast
  text: "the apple and the juice box both go on the tray"
  expect: {type: goal, literals: [["on", apple, tray], ["on", juice box, tray]]}
- category: conjunction
  scene: kitchen
  text: "move the cheezit to the top shelf and the mustard to the bottom shelf"
  expect: {type: goal, literals: [["on", cheezit, top shelf], ["on", mustard, bottom shelf]]}
- category: conjunction
  scene: kitchen
  text: "could the glass and the water bottle go in the dish area"
  expect: {type: goal, literals: [["in", glass, dish area], ["in", bottle, dish area]]}
- category: conjunction
  scene: breakfast
  text: "Put the mug in zone 1, and the bowl in zone 3."
  expect: {type: goal, literals: [["in", mug, zone 1], ["in", bowl, zone 3]]}

# ---------------------------------------------------------------- sequence
- category: sequence
  scene: blocks
  text: "first take the blue block and put it on the table, then put the green block on the red one"
  expect: {type: goal, literals: [["on", blue block, table], ["on", green block, red block]]}
- category: sequence
  scene: twins
  text: "put red block 1 on the big green block, and once that's done the small green one goes on top"
  expect: {type: goal, literals: [["on", red block 1, big green block], ["on", small green block, red block 1]]}
  note: "'on top' = on the block just placed (conventions' 'then put green on top')"
- category: sequence
  scene: kitchen
  text: "move the cheezit to the right table, then the pringles to zone 2, and lastly put the mustard on the top shelf"
  expect: {type: goal, literals: [["on", cheezit, right table], ["in", pringles, zone 2], ["on", mustard, top shelf]]}
- category: sequence
  scene: breakfast
  text: "okay, first the lemon goes on the counter, and after that put the apple on the tray"
  expect: {type: goal, literals: [["on", lemon, counter], ["on", apple, tray]]}

# ---------------------------------------------------------------- declarative
- category: declarative
  scene: kitchen
  text: "I'd really like the pringles to end up on the top shelf"
  expect: {type: goal, literals: [["on", pringles, top shelf]]}
- category: declarative
  scene: twins
  text: "what I want is the yellow block sitting on top of the big green block"
  expect: {type: goal, literals: [["on", yellow block, big green block]]}
- category: declarative
  scene: kitchen
  text: "ideally the mustard would be over on the left table"
  expect: {type: goal, literals: [["on", mustard, left table]]}
- category: declarative
  scene: blocks
  text: "it'd be great if the red block were on the green one"
  expect: {type: goal, literals: [["on", red block, green block]]}

# ---------------------------------------------------------------- quantifier
- category: quantifier
  scene: kitchen
  text: "put everything that's on the left table onto the bottom shelf"
  expect: {type: goal, literals: [["on", cheezit, bottom shelf], ["on", pringles, bottom shelf], ["on", bottle, bottom shelf]]}
- category: quantifier
  scene: breakfast
  text: "put both cups on the tray"
  expect: {type: goal, literals: [["on", mug, tray], ["on", bowl, tray]]}
  note: "mug and bowl are the two objects of kind cup"
- category: quantifier
  scene: blocks
  text: "set all four blocks on the table"
  expect: {type: goal, literals: [["on", yellow block, table], ["on", green block, table], ["on", red block, table], ["on", blue block, table]]}
  note: "yellow and red already stand on the table and are still listed (conventions)"
- category: quantifier
  scene: kitchen
  text: "move both bottles to the right table"
  expect: {type: goal, literals: [["on", bottle, right table], ["on", mustard, right table]]}
  note: "'both bottles' = both objects of kind bottle (bottle, mustard)"

# ---------------------------------------------------------------- category
- category: category
  scene: kitchen
  text: "hey fetch, all the snacks up on the top shelf please"
  expect: {type: goal, literals: [["on", cheezit, top shelf], ["on", pringles, top shelf]]}
- category: category
  scene: breakfast
  text: "shove all the fruit into zone 2"
  expect: {type: goal, literals: [["in", apple, zone 2], ["in", lemon, zone 2]]}
- category: category
  scene: kitchen
  text: "put the condiments on the bottom shelf"
  expect: {type: goal, literals: [["on", mustard, bottom shelf]]}
- category: category
  scene: breakfast
  text: "move the drinks into zone 1"
  expect: {type: goal, literals: [["in", juice box, zone 1]]}

# ---------------------------------------------------------------- reference
- category: reference
  scene: breakfast
  before: ["pick up the apple"]
  text: "and put it on the tray"
  expect: {type: goal, literals: [["on", apple, tray]]}
- category: reference
  scene: twins
  before: ["pick up the red block", "the one on the left"]
  text: "actually, the other one"
  expect: {type: goal, literals: [[holding, red block 2]]}
- category: reference
  scene: blocks
  text: "take the block which is under the blue one and put it on the green one"
  expect: {type: goal, literals: [["on", red block, green block]]}
- category: reference
  scene: twins
  text: "pick up the second block from the left"
  expect: {type: goal, literals: [[holding, yellow block]]}
  note: "left to right (by y): red block 1 -0.25, yellow -0.10, big green 0.00, small green 0.05, red block 2 0.25"
- category: reference
  scene: kitchen
  text: "the cup which is on the right table, put it in the dish area"
  expect: {type: goal, literals: [["in", glass, dish area]]}
- category: reference
  scene: twins
  text: "pick up the smallest block"
  expect: {type: goal, literals: [[holding, small green block]]}
  note: "sizes: small green 0.04, red 0.05, yellow 0.05, big green 0.065"

# ---------------------------------------------------------------- spatial
- category: spatial
  scene: twins
  text: "put the red block on the left on top of the big green block"
  expect: {type: goal, literals: [["on", red block 1, big green block]]}
- category: spatial
  scene: twins
  text: "move the green block that's closest to me onto the yellow block"
  expect: {type: goal, literals: [["on", small green block, yellow block]]}
  note: "green blocks: small at x=0.65, big at x=0.40; closest to the person = larger x"
- category: spatial
  scene: kitchen
  text: "grab the thing nearest to you"
  expect: {type: goal, literals: [[holding, bottle]]}
  note: "distance to the robot: bottle 0.447, glass 0.566, mustard 0.579, ..."
- category: spatial
  scene: kitchen
  text: "put the snack that's closest to me in zone 2"
  expect: {type: goal, literals: [["in", cheezit, zone 2]]}
  note: "snacks: cheezit x=0.58, pringles x=0.56 (distance to the person 0.658 vs 0.755)"
- category: spatial
  scene: kitchen
  text: "hey fetch, take the object right next to the mustard and put it on the left table"
  expect: {type: goal, literals: [["on", sponge, left table]]}
  note: "sponge is 8 cm from the mustard; nothing else within 15 cm"
- category: spatial
  scene: breakfast
  text: "grab whatever's next to the juice box"
  expect: {type: goal, literals: [[holding, bowl]]}
  note: "bowl is 14.3 cm from the juice box (within 15 cm); mug 24 cm, sponge 28 cm"
- category: spatial
  scene: breakfast
  text: "pick up the fruit furthest from me"
  expect: {type: goal, literals: [[holding, lemon]]}
  note: "fruit: lemon x=0.45, apple x=0.66; far = smallest x"

# ---------------------------------------------------------------- clarify
- category: clarify
  scene: twins
  text: "take the red block over to the yellow one"
  expect: {type: clarify, candidates: [red block 1, red block 2]}
- category: clarify
  scene: twins
  before: ["take the red block over to the yellow one"]
  text: "the one on the right"
  expect: {type: goal, literals: [["on", red block 2, yellow block]]}
- category: clarify
  scene: kitchen
  text: "set the glass down on the table"
  expect: {type: clarify, candidates: [left table, right table]}
- category: clarify
  scene: kitchen
  before: ["set the glass down on the table"]
  text: "left"
  expect: {type: goal, literals: [["on", glass, left table]]}
- category: clarify
  scene: kitchen
  text: "stick the cheezit on the shelf"
  expect: {type: clarify, candidates: [top shelf, bottom shelf]}
- category: clarify
  scene: kitchen
  before: ["stick the cheezit on the shelf"]
  text: "the bottom one, thanks"
  expect: {type: goal, literals: [["on", cheezit, bottom shelf]]}
- category: clarify
  scene: breakfast
  text: "grab the cup"
  expect: {type: clarify, candidates: [mug, bowl]}
- category: clarify
  scene: kitchen
  text: "pick up the yellow thing"
  expect: {type: clarify, candidates: [mustard, sponge]}

# ---------------------------------------------------------------- actions
- category: actions
  scene: kitchen
  text: "could you pour some water from the bottle into the glass"
  expect: {type: actions, actions: [[pick, bottle], [pour, glass], [place, left table]]}
- category: actions
  scene: kitchen
  text: "go ahead and pour into the glass"
  expect: {type: actions, actions: [[pick, bottle], [pour, glass], [place, left table]]}
  note: "no source named: the bottle is the only object with contains:"
- category: actions
  scene: breakfast
  text: "wipe down the counter"
  expect: {type: actions, actions: [[pick, sponge], [wipe, counter]]}
- category: actions
  scene: blocks
  text: "hey baxter, say hi to everyone"
  expect: {type: actions, actions: [[wave]]}
- category: actions
  scene: twins
  text: "go back to your home position"
  expect: {type: actions, actions: [[ready]]}
- category: actions
  scene: blocks
  text: "open your gripper"
  expect: {type: actions, actions: [[open_hand]]}
- category: actions
  scene: breakfast
  text: "put the apple on the tray, then wave at me"
  expect: {type: actions, actions: [[achieve, "on(apple, tray)"], [wave]]}
- category: actions
  scene: kitchen
  text: "move the glass into the dish area and then wipe the right table"
  expect: {type: actions, actions: [[achieve, "in(glass, dish area)"], [pick, sponge], [wipe, right table]]}

# ---------------------------------------------------------------- stop
- category: stop
  scene: blocks
  text: "STOP!"
  expect: {type: stop}
- category: stop
  scene: kitchen
  text: "whoa whoa, halt"
  expect: {type: stop}
- category: stop
  scene: twins
  text: "freeze right there"
  expect: {type: stop}
- category: stop
  scene: breakfast
  before: ["put the mug on the tray"]
  text: "never mind, cancel that"
  expect: {type: stop}

# ---------------------------------------------------------------- query
- category: query
  scene: kitchen
  text: "what's on the left table right now?"
  expect: {type: query, question: "on", subject: left table}
- category: query
  scene: breakfast
  text: "is there anything in zone 3?"
  expect: {type: query, question: "on", subject: zone 3}
- category: query
  scene: breakfast
  text: "hey fetch, where did the juice go?"
  expect: {type: query, question: where, subject: juice box}
- category: query
  scene: twins
  text: "what've you got in your gripper?"
  expect: {type: query, question: holding, subject: null}
- category: query
  scene: kitchen
  text: "tell me what you can see"
  expect: {type: query, question: see, subject: null}
- category: query
  scene: breakfast
  text: "remind me which rules are active"
  expect: {type: query, question: rules, subject: null}

# ---------------------------------------------------------------- rule_admin
- category: rule_admin
  scene: kitchen
  text: "turn off rule two"
  expect: {type: rule_admin, op: disable, rule: "2", value: null}
- category: rule_admin
  scene: breakfast
  text: "get rid of every single rule"
  expect: {type: rule_admin, op: remove, rule: all, value: null}
- category: rule_admin
  scene: kitchen
  text: "move rule 3 to the top of the list"
  expect: {type: rule_admin, op: move, rule: "3", value: top}
- category: rule_admin
  scene: breakfast
  text: "please re-enable the first rule"
  expect: {type: rule_admin, op: enable, rule: "1", value: null}
- category: rule_admin
  scene: kitchen
  text: "rename rule 2 to snack patrol"
  expect: {type: rule_admin, op: rename, rule: "2", value: snack patrol}
- category: rule_admin
  scene: breakfast
  text: "put the fruit rule at the bottom"
  expect: {type: rule_admin, op: move, rule: fruit, value: bottom}

# ---------------------------------------------------------------- approval
- category: approval
  scene: breakfast
  before: ["when the mug is in zone 1, put it on the tray"]
  text: "yes please"
  expect: {type: approval, answer: "yes"}
- category: approval
  scene: kitchen
  before: ["every ten minutes wipe the left table"]
  text: "nope"
  expect: {type: approval, answer: "no"}
- category: approval
  scene: breakfast
  before: ["if there's fruit in zone 1 move it to the tray"]
  text: "not quite, I meant zone 2 not zone 1"
  expect: {type: approval, answer: feedback}
- category: approval
  scene: breakfast
  before: ["wipe the counter every hour"]
  text: "close, but make it every two hours instead"
  expect: {type: approval, answer: feedback}

# ---------------------------------------------------------------- error
- category: error
  scene: blocks
  text: "grab the orange block"
  expect: {error: UNKNOWN_OBJECT}
- category: error
  scene: twins
  text: "stack the blue block on the yellow one"
  expect: {error: UNKNOWN_OBJECT}
  note: "twins has no blue block"
- category: error
  scene: kitchen
  text: "put the glass in the sink"
  expect: {error: UNKNOWN_PLACE}
- category: error
  scene: kitchen
  text: "could you put the sponge in zone 3"
  expect: {error: UNKNOWN_PLACE}
  note: "kitchen has zones 1 and 2 only"
- category: error
  scene: twins
  text: "put the yellow block on top of the yellow block"
  expect: {error: SAME_OBJECT}
- category: error
  scene: breakfast
  text: "stack the mug on itself"
  expect: {error: SAME_OBJECT}
- category: error
  scene: breakfast
  text: "I had pancakes for breakfast this morning"
  expect: {error: NOT_UNDERSTOOD}
- category: error
  scene: blocks
  text: "blorp flim the zorp"
  expect: {error: NOT_UNDERSTOOD}

# ================================================================ rules
# ---------------------------------------------------------------- rule_zone
- category: rule_zone
  scene: kitchen
  text: "when the cheezit is in zone 1, put it on the top shelf"
  expect: {type: rule_draft, trigger: {class: zone, where: zone 1, what: cheezit, category: null}, actions: [[pick, cheezit], [place, top shelf]]}
- category: rule_zone
  scene: kitchen
  text: "put it on the bottom shelf whenever the pringles end up in zone 2"
  expect: {type: rule_draft, trigger: {class: zone, where: zone 2, what: pringles, category: null}, actions: [[pick, pringles], [place, bottom shelf]]}
- category: rule_zone
  scene: breakfast
  text: "if there's any fruit in zone 1, move it onto the tray"
  expect: {type: rule_draft, trigger: {class: zone, where: zone 1, what: null, category: fruit}, actions: [[pick, it], [place, tray]]}
- category: rule_zone
  scene: breakfast
  text: "whenever something lands on the tray, give me a wave"
  expect: {type: rule_draft, trigger: {class: zone, where: tray, what: null, category: null}, actions: [[wave]]}
- category: rule_zone
  scene: kitchen
  text: "every time someone drops the glass in zone 2, pop it in the dish area"
  expect: {type: rule_draft, trigger: {class: zone, where: zone 2, what: glass, category: null}, actions: [[pick, glass], [place, dish area]]}
- category: rule_zone
  scene: breakfast
  text: "as soon as the mug shows up in zone 3, put it on the tray"
  expect: {type: rule_draft, trigger: {class: zone, where: zone 3, what: mug, category: null}, actions: [[pick, mug], [place, tray]]}
- category: rule_zone
  scene: kitchen
  text: "hey fetch, if a snack gets put in zone 1 I want it moved to the right table"
  expect: {type: rule_draft, trigger: {class: zone, where: zone 1, what: null, category: snacks}, actions: [[pick, it], [place, right table]]}
- category: rule_zone
  scene: breakfast
  text: "whenever anything is put in zone 1, move it to zone 3"
  expect: {type: rule_draft, trigger: {class: zone, where: zone 1, what: null, category: null}, actions: [[pick, it], [place, zone 3]]}
- category: rule_zone
  scene: kitchen
  text: "if I leave the mustard in zone 1, put it back on the right table"
  expect: {type: rule_draft, trigger: {class: zone, where: zone 1, what: mustard, category: null}, actions: [[pick, mustard], [place, right table]]}
- category: rule_zone
  scene: kitchen
  text: "when any cup is in zone 1 put it in the dish area"
  expect: {type: rule_draft, trigger: {class: zone, where: zone 1, what: null, category: cup}, actions: [[pick, it], [place, dish area]]}
- category: rule_zone
  scene: breakfast
  text: "each time the apple is placed in zone 2 wave at me"
  expect: {type: rule_draft, trigger: {class: zone, where: zone 2, what: apple, category: null}, actions: [[wave]]}
- category: rule_zone
  scene: kitchen
  text: "when the sponge is in zone 2, clean the left table"
  expect: {type: rule_draft, trigger: {class: zone, where: zone 2, what: sponge, category: null}, actions: [[pick, sponge], [wipe, left table]]}
- category: rule_zone
  scene: breakfast
  text: "move the bowl onto the tray whenever it's in zone 1"
  expect: {type: rule_draft, trigger: {class: zone, where: zone 1, what: bowl, category: null}, actions: [[pick, bowl], [place, tray]]}
- category: rule_zone
  scene: kitchen
  text: "if any food ends up in zone 2 then stick it on the top shelf"
  expect: {type: rule_draft, trigger: {class: zone, where: zone 2, what: null, category: food}, actions: [[pick, it], [place, top shelf]]}
- category: rule_zone
  scene: breakfast
  text: "any time a drink is in zone 3, put it back on the counter"
  expect: {type: rule_draft, trigger: {class: zone, where: zone 3, what: null, category: drinks}, actions: [[pick, it], [place, counter]]}
- category: rule_zone
  scene: kitchen
  text: "whenever zone 1 has something in it, move that thing to zone 2"
  expect: {type: rule_draft, trigger: {class: zone, where: zone 1, what: null, category: null}, actions: [[pick, it], [place, zone 2]]}
- category: rule_zone
  scene: breakfast
  text: "should the lemon ever get moved into zone 2, put it back on the tray"
  expect: {type: rule_draft, trigger: {class: zone, where: zone 2, what: lemon, category: null}, actions: [[pick, lemon], [place, tray]]}
- category: rule_zone
  scene: kitchen
  text: "hello baxter, I'd like a rule: when the cheezit lands on the right table, put it in zone 1"
  expect: {type: rule_draft, trigger: {class: zone, where: right table, what: cheezit, category: null}, actions: [[pick, cheezit], [place, zone 1]]}
- category: rule_zone
  scene: breakfast
  text: "when a cup gets put in zone 2, move it onto the tray and then wave"
  expect: {type: rule_draft, trigger: {class: zone, where: zone 2, what: null, category: cup}, actions: [[pick, it], [place, tray], [wave]]}
- category: rule_zone
  scene: kitchen
  text: "if something is in the dish area, move it onto the top shelf"
  expect: {type: rule_draft, trigger: {class: zone, where: dish area, what: null, category: null}, actions: [[pick, it], [place, top shelf]]}
- category: rule_zone
  scene: breakfast
  text: "okay so, um, if the sponge is ever in zone 1, put it in zone 3"
  expect: {type: rule_draft, trigger: {class: zone, where: zone 1, what: sponge, category: null}, actions: [[pick, sponge], [place, zone 3]]}
- category: rule_zone
  scene: kitchen
  text: "whenever there's a condiment in zone 1, put it on the bottom shelf"
  expect: {type: rule_draft, trigger: {class: zone, where: zone 1, what: null, category: condiments}, actions: [[pick, it], [place, bottom shelf]]}

# ---------------------------------------------------------------- rule_zone_time
- category: rule_zone_time
  scene: breakfast
  text: "if the mug stays in zone 1 for 30 seconds, put it on the tray"
  expect: {type: rule_draft, trigger: {class: zone_time, where: zone 1, seconds: 30, what: mug, category: null}, actions: [[pick, mug], [place, tray]]}
- category: rule_zone_time
  scene: kitchen
  text: "once the glass has been sitting in zone 2 for a minute, move it to the dish area"
  expect: {type: rule_draft, trigger: {class: zone_time, where: zone 2, seconds: 60, what: glass, category: null}, actions: [[pick, glass], [place, dish area]]}
- category: rule_zone_time
  scene: breakfast
  text: "when the bowl is in zone 3, wait 10 seconds and then put it on the tray"
  expect: {type: rule_draft, trigger: {class: zone_time, where: zone 3, seconds: 10, what: bowl, category: null}, actions: [[pick, bowl], [place, tray]]}
- category: rule_zone_time
  scene: kitchen
  text: "if any snack remains in zone 1 for more than two minutes, put it on the top shelf"
  expect: {type: rule_draft, trigger: {class: zone_time, where: zone 1, seconds: 120, what: null, category: snacks}, actions: [[pick, it], [place, top shelf]]}
- category: rule_zone_time
  scene: breakfast
  text: "put it back on the counter if anything is left on the tray for five minutes"
  expect: {type: rule_draft, trigger: {class: zone_time, where: tray, seconds: 300, what: null, category: null}, actions: [[pick, it], [place, counter]]}
- category: rule_zone_time
  scene: kitchen
  text: "whenever the pringles have been in zone 2 for 45 seconds, wave at me"
  expect: {type: rule_draft, trigger: {class: zone_time, where: zone 2, seconds: 45, what: pringles, category: null}, actions: [[wave]]}
- category: rule_zone_time
  scene: breakfast
  text: "if fruit sits in zone 2 for half a minute, move it onto the tray"
  expect: {type: rule_draft, trigger: {class: zone_time, where: zone 2, seconds: 30, what: null, category: fruit}, actions: [[pick, it], [place, tray]]}
- category: rule_zone_time
  scene: kitchen
  text: "when something's been in the dish area for ten minutes, put it on the bottom shelf"
  expect: {type: rule_draft, trigger: {class: zone_time, where: dish area, seconds: 600, what: null, category: null}, actions: [[pick, it], [place, bottom shelf]]}
- category: rule_zone_time
  scene: breakfast
  text: "hey fetch, after the juice box has been in zone 1 for twenty seconds, put it in zone 3"
  expect: {type: rule_draft, trigger: {class: zone_time, where: zone 1, seconds: 20, what: juice box, category: null}, actions: [[pick, juice box], [place, zone 3]]}
- category: rule_zone_time
  scene: kitchen
  text: "if the mustard is still in zone 1 after 15 seconds, take it to the right table"
  expect: {type: rule_draft, trigger: {class: zone_time, where: zone 1, seconds: 15, what: mustard, category: null}, actions: [[pick, mustard], [place, right table]]}
- category: rule_zone_time
  scene: breakfast
  text: "when the apple has stayed on the tray for a minute and a half, put it in zone 2"
  expect: {type: rule_draft, trigger: {class: zone_time, where: tray, seconds: 90, what: apple, category: null}, actions: [[pick, apple], [place, zone 2]]}
- category: rule_zone_time
  scene: kitchen
  text: "any cup that's been left in zone 1 for over a minute should go to the dish area"
  expect: {type: rule_draft, trigger: {class: zone_time, where: zone 1, seconds: 60, what: null, category: cup}, actions: [[pick, it], [place, dish area]]}
- category: rule_zone_time
  scene: breakfast
  text: "give me a wave if the lemon's in zone 3 for 1 minute"
  expect: {type: rule_draft, trigger: {class: zone_time, where: zone 3, seconds: 60, what: lemon, category: null}, actions: [[wave]]}
- category: rule_zone_time
  scene: kitchen
  text: "wipe the left table once the sponge has been in zone 1 for 5 seconds"
  expect: {type: rule_draft, trigger: {class: zone_time, where: zone 1, seconds: 5, what: sponge, category: null}, actions: [[pick, sponge], [wipe, left table]]}
- category: rule_zone_time
  scene: breakfast
  text: "when anything stays in zone 2 for 2 minutes move it to zone 1"
  expect: {type: rule_draft, trigger: {class: zone_time, where: zone 2, seconds: 120, what: null, category: null}, actions: [[pick, it], [place, zone 1]]}
- category: rule_zone_time
  scene: kitchen
  text: "if the bottle sits on the right table for a quarter of an hour, put it back on the left table"
  expect: {type: rule_draft, trigger: {class: zone_time, where: right table, seconds: 900, what: bottle, category: null}, actions: [[pick, bottle], [place, left table]]}

# ---------------------------------------------------------------- rule_time
- category: rule_time
  scene: blocks
  text: "in 30 seconds, put the green block on the red one"
  expect: {type: rule_draft, trigger: {class: time, after_s: 30}, actions: [[pick, green block], [place, red block]]}
- category: rule_time
  scene: kitchen
  text: "once five minutes have passed, put the glass in the dish area"
  expect: {type: rule_draft, trigger: {class: time, after_s: 300}, actions: [[pick, glass], [place, dish area]]}
- category: rule_time
  scene: breakfast
  text: "give it 90 seconds and then pour some juice into the mug"
  expect: {type: rule_draft, trigger: {class: time, after_s: 90}, actions: [[pick, juice box], [pour, mug], [place, counter]]}
- category: rule_time
  scene: twins
  text: "stack the yellow block on the big green block in ten minutes"
  expect: {type: rule_draft, trigger: {class: time, after_s: 600}, actions: [[pick, yellow block], [place, big green block]]}
- category: rule_time
  scene: kitchen
  text: "in half an hour, put the pringles on the top shelf"
  expect: {type: rule_draft, trigger: {class: time, after_s: 1800}, actions: [[pick, pringles], [place, top shelf]]}
- category: rule_time
  scene: breakfast
  text: "an hour from now, put the bowl on the tray"
  expect: {type: rule_draft, trigger: {class: time, after_s: 3600}, actions: [[pick, bowl], [place, tray]]}
- category: rule_time
  scene: blocks
  text: "hey fetch, in 45 seconds wave at me"
  expect: {type: rule_draft, trigger: {class: time, after_s: 45}, actions: [[wave]]}
- category: rule_time
  scene: kitchen
  text: "fifteen minutes from now, clean the right table with the sponge"
  expect: {type: rule_draft, trigger: {class: time, after_s: 900}, actions: [[pick, sponge], [wipe, right table]]}
- category: rule_time
  scene: twins
  text: "after 20 secs put red block 2 on red block 1"
  expect: {type: rule_draft, trigger: {class: time, after_s: 20}, actions: [[pick, red block 2], [place, red block 1]]}
- category: rule_time
  scene: breakfast
  text: "in a minute and a half, move the apple into zone 1"
  expect: {type: rule_draft, trigger: {class: time, after_s: 90}, actions: [[pick, apple], [place, zone 1]]}
- category: rule_time
  scene: kitchen
  text: "three quarters of an hour from now, put whatever is in the dish area on the bottom shelf"
  expect: {type: rule_draft, trigger: {class: time, after_s: 2700}, actions: [[pick, it], [place, bottom shelf]]}
- category: rule_time
  scene: blocks
  text: "set the blue block on the table after 2 minutes"
  expect: {type: rule_draft, trigger: {class: time, after_s: 120}, actions: [[pick, blue block], [place, table]]}
- category: rule_time
  scene: breakfast
  text: "in 5 mins put the mug in zone 2"
  expect: {type: rule_draft, trigger: {class: time, after_s: 300}, actions: [[pick, mug], [place, zone 2]]}
- category: rule_time
  scene: kitchen
  text: "after one hour, put the mustard back on the right table"
  expect: {type: rule_draft, trigger: {class: time, after_s: 3600}, actions: [[pick, mustard], [place, right table]]}
- category: rule_time
  scene: twins
  text: "please wait twelve seconds and then put the small green block on the yellow one"
  expect: {type: rule_draft, trigger: {class: time, after_s: 12}, actions: [[pick, small green block], [place, yellow block]]}
- category: rule_time
  scene: breakfast
  text: "in two hours, wipe the tray"
  expect: {type: rule_draft, trigger: {class: time, after_s: 7200}, actions: [[pick, sponge], [wipe, tray]]}
- category: rule_time
  scene: kitchen
  text: "um, in like forty seconds, pour water into the glass"
  expect: {type: rule_draft, trigger: {class: time, after_s: 40}, actions: [[pick, bottle], [pour, glass], [place, left table]]}

# ---------------------------------------------------------------- rule_periodic
- category: rule_periodic
  scene: kitchen
  text: "every 5 minutes, move anything in zone 1 to the right table"
  expect: {type: rule_draft, trigger: {class: time, every_s: 300}, actions: [[pick, it], [place, right table]]}
- category: rule_periodic
  scene: breakfast
  text: "wipe the counter every hour"
  expect: {type: rule_draft, trigger: {class: time, every_s: 3600}, actions: [[pick, sponge], [wipe, counter]]}
- category: rule_periodic
  scene: blocks
  text: "wave at me every thirty seconds"
  expect: {type: rule_draft, trigger: {class: time, every_s: 30}, actions: [[wave]]}
- category: rule_periodic
  scene: kitchen
  text: "every fifteen minutes, clean the left table"
  expect: {type: rule_draft, trigger: {class: time, every_s: 900}, actions: [[pick, sponge], [wipe, left table]]}
- category: rule_periodic
  scene: breakfast
  text: "every 10 minutes put whatever's in zone 2 on the tray"
  expect: {type: rule_draft, trigger: {class: time, every_s: 600}, actions: [[pick, it], [place, tray]]}
- category: rule_periodic
  scene: kitchen
  text: "hey fetch, once an hour put whatever is in the dish area on the top shelf"
  expect: {type: rule_draft, trigger: {class: time, every_s: 3600}, actions: [[pick, it], [place, top shelf]]}
  note: "'once an hour' is periodic, not the zone-trigger 'once'"
- category: rule_periodic
  scene: twins
  text: "every two minutes, stack red block 1 on red block 2"
  expect: {type: rule_draft, trigger: {class: time, every_s: 120}, actions: [[pick, red block 1], [place, red block 2]]}
- category: rule_periodic
  scene: breakfast
  text: "every half hour, pour juice into the mug"
  expect: {type: rule_draft, trigger: {class: time, every_s: 1800}, actions: [[pick, juice box], [pour, mug], [place, counter]]}
- category: rule_periodic
  scene: kitchen
  text: "every 45 seconds give a wave"
  expect: {type: rule_draft, trigger: {class: time, every_s: 45}, actions: [[wave]]}
- category: rule_periodic
  scene: breakfast
  text: "hourly, move anything on the tray to zone 1"
  expect: {type: rule_draft, trigger: {class: time, every_s: 3600}, actions: [[pick, it], [place, zone 1]]}
- category: rule_periodic
  scene: kitchen
  text: "every three hours wipe down the right table"
  expect: {type: rule_draft, trigger: {class: time, every_s: 10800}, actions: [[pick, sponge], [wipe, right table]]}
- category: rule_periodic
  scene: blocks
  text: "every minute put the blue block on the yellow one"
  expect: {type: rule_draft, trigger: {class: time, every_s: 60}, actions: [[pick, blue block], [place, yellow block]]}
- category: rule_periodic
  scene: breakfast
  text: "could you give me a wave every 90 seconds"
  expect: {type: rule_draft, trigger: {class: time, every_s: 90}, actions: [[wave]]}
- category: rule_periodic
  scene: kitchen
  text: "every twenty minutes take whatever's in zone 2 and put it on the bottom shelf"
  expect: {type: rule_draft, trigger: {class: time, every_s: 1200}, actions: [[pick, it], [place, bottom shelf]]}
- category: rule_periodic
  scene: breakfast
  text: "every 2 hours clean the tray with the sponge"
  expect: {type: rule_draft, trigger: {class: time, every_s: 7200}, actions: [[pick, sponge], [wipe, tray]]}
- category: rule_periodic
  scene: twins
  text: "say hi every ten seconds"
  expect: {type: rule_draft, trigger: {class: time, every_s: 10}, actions: [[wave]]}

# ---------------------------------------------------------------- rule_time_of_day
- category: rule_time_of_day
  scene: breakfast
  text: "on weekdays at 6:45 in the morning, pour some juice into the mug"
  expect: {type: rule_draft, trigger: {class: time, at: "06:45", weekdays: [mon, tue, wed, thu, fri]}, actions: [[pick, juice box], [pour, mug], [place, counter]]}
- category: rule_time_of_day
  scene: kitchen
  text: "at 10 tonight put the glass in the dish area"
  expect: {type: rule_draft, trigger: {class: time, at: "22:00", weekdays: []}, actions: [[pick, glass], [place, dish area]]}
- category: rule_time_of_day
  scene: breakfast
  text: "wipe down the worktop at midnight"
  expect: {type: rule_draft, trigger: {class: time, at: "00:00", weekdays: []}, actions: [[pick, sponge], [wipe, counter]]}
- category: rule_time_of_day
  scene: kitchen
  text: "every day at noon put the mustard on the left table"
  expect: {type: rule_draft, trigger: {class: time, at: "12:00", weekdays: []}, actions: [[pick, mustard], [place, left table]]}
- category: rule_time_of_day
  scene: breakfast
  text: "on saturdays and sundays at 9:30 give me a wave"
  expect: {type: rule_draft, trigger: {class: time, at: "09:30", weekdays: [sat, sun]}, actions: [[wave]]}
- category: rule_time_of_day
  scene: kitchen
  text: "every monday at 8 am wipe the left table"
  expect: {type: rule_draft, trigger: {class: time, at: "08:00", weekdays: [mon]}, actions: [[pick, sponge], [wipe, left table]]}
- category: rule_time_of_day
  scene: breakfast
  text: "at half past seven put the bowl on the tray"
  expect: {type: rule_draft, trigger: {class: time, at: "07:30", weekdays: []}, actions: [[pick, bowl], [place, tray]]}
- category: rule_time_of_day
  scene: blocks
  text: "at 5 pm every day stack the red block on the yellow block"
  expect: {type: rule_draft, trigger: {class: time, at: "17:00", weekdays: []}, actions: [[pick, red block], [place, yellow block]]}
- category: rule_time_of_day
  scene: kitchen
  text: "every friday evening at 6, clean the right table"
  expect: {type: rule_draft, trigger: {class: time, at: "18:00", weekdays: [fri]}, actions: [[pick, sponge], [wipe, right table]]}
- category: rule_time_of_day
  scene: breakfast
  text: "at quarter to eight on weekdays move the mug to zone 2"
  expect: {type: rule_draft, trigger: {class: time, at: "07:45", weekdays: [mon, tue, wed, thu, fri]}, actions: [[pick, mug], [place, zone 2]]}
- category: rule_time_of_day
  scene: twins
  text: "every tuesday and thursday at 3:20 pm, wave"
  expect: {type: rule_draft, trigger: {class: time, at: "15:20", weekdays: [tue, thu]}, actions: [[wave]]}
- category: rule_time_of_day
  scene: kitchen
  text: "at 11 at night, put whatever's in zone 1 on the bottom shelf"
  expect: {type: rule_draft, trigger: {class: time, at: "23:00", weekdays: []}, actions: [[pick, it], [place, bottom shelf]]}
- category: rule_time_of_day
  scene: breakfast
  text: "on weekends at 8 in the morning pour juice into the bowl"
  expect: {type: rule_draft, trigger: {class: time, at: "08:00", weekdays: [sat, sun]}, actions: [[pick, juice box], [pour, bowl], [place, counter]]}
- category: rule_time_of_day
  scene: kitchen
  text: "every morning at 7 put the cheezit on the right table"
  expect: {type: rule_draft, trigger: {class: time, at: "07:00", weekdays: []}, actions: [[pick, cheezit], [place, right table]]}
- category: rule_time_of_day
  scene: blocks
  text: "at 14:30 put the green block on the blue one"
  expect: {type: rule_draft, trigger: {class: time, at: "14:30", weekdays: []}, actions: [[pick, green block], [place, blue block]]}
- category: rule_time_of_day
  scene: breakfast
  text: "every wednesday at ten past nine, wipe the tray"
  expect: {type: rule_draft, trigger: {class: time, at: "09:10", weekdays: [wed]}, actions: [[pick, sponge], [wipe, tray]]}
- category: rule_time_of_day
  scene: kitchen
  text: "at six thirty in the evening every day, pour water into the glass"
  expect: {type: rule_draft, trigger: {class: time, at: "18:30", weekdays: []}, actions: [[pick, bottle], [pour, glass], [place, left table]]}
- category: rule_time_of_day
  scene: twins
  text: "hey baxter, on mondays, wednesdays and fridays at 4 pm put the yellow block on red block 2"
  expect: {type: rule_draft, trigger: {class: time, at: "16:00", weekdays: [mon, wed, fri]}, actions: [[pick, yellow block], [place, red block 2]]}
- category: rule_time_of_day
  scene: breakfast
  text: "at 1 o'clock in the afternoon, move the apple onto the tray"
  expect: {type: rule_draft, trigger: {class: time, at: "13:00", weekdays: []}, actions: [[pick, apple], [place, tray]]}
