# MARCER-style check_condition sentences in the kitchen scene (examples/scenes/kitchen.yaml):
# how a MARCER user or its LLM writes a condition. Each gives the sentence, its `type=`
# (null: none), and what it must mean there: the objects the subject can be (sorted; [] =
# anything), the place, the dwell seconds, the property or the time of day. {x} is a loop
# variable.
#
# `written_first`: written from situations before the sentence reader was tuned on them
# (36 of 48 read right then; the reader was then tuned on them). `unseen`: written after
# that tuning and measured before any change (29 of 30; "is in the food category" was then
# added). `miss`: a known miss, kept to be seen (the parser's resolver does not read "cheez
# it box" as the cheezit).
written_first:
  - {text: "cheezit is in zone 1", type: location, objects: [cheezit], place: zone 1}
  - {text: "the cheez it box is in zone 1", type: location, objects: [cheezit], place: zone 1, miss: true}
  - {text: "is the cup in zone 2", type: location, objects: [glass], place: zone 2}
  - {text: "cup in zone 2", type: location, objects: [glass], place: zone 2}
  - {text: "The glass is on the right table.", type: location, objects: [glass], place: right table}
  - {text: "any object is in zone 1", type: location, objects: [], place: zone 1}
  - {text: "an object is in zone 2", type: zone, objects: [], place: zone 2}
  - {text: "something is on the top shelf", type: location, objects: [], place: top shelf}
  - {text: "there is a snack in zone 1", type: location, objects: [cheezit, pringles], place: zone 1}
  - {text: "there are snacks in zone 1", type: location, objects: [cheezit, pringles], place: zone 1}
  - {text: "the mustard is located in zone 2", type: location, objects: [mustard], place: zone 2}
  - {text: "the bottle is placed in zone 1", type: location, objects: [bottle], place: zone 1}
  - {text: "the sponge is inside the dish area", type: zone, objects: [sponge], place: dish area}
  - {text: "the water bottle is on the table on the left", type: location, objects: [bottle], place: left table}
  - {text: "the red box is in zone 1", type: location, objects: [cheezit], place: zone 1}
  - {text: "the sponge has been in the dish area for 10 seconds", type: location, objects: [sponge], place: dish area, seconds: 10}
  - {text: "the sponge stays in the dish area for 30 seconds", type: zone, objects: [sponge], place: dish area, seconds: 30}
  - {text: "the cup has been in zone 2 for more than 10 seconds", type: location, objects: [glass], place: zone 2, seconds: 10}
  - {text: "the cup is in zone 2 for 5 minutes", type: location, objects: [glass], place: zone 2, seconds: 300}
  - {text: "the pringles have been on the left table for a minute", type: null, objects: [pringles], place: left table, seconds: 60}
  - {text: "zone 1 contains the cheezit", type: location, objects: [cheezit], place: zone 1}
  - {text: "zone 2 has a cup in it", type: location, objects: [glass], place: zone 2}
  - {text: "the bottle is at zone 1", type: location, objects: [bottle], place: zone 1}
  - {text: "the mustard is on the bottom shelf", type: null, objects: [mustard], place: bottom shelf}
  - {text: "{x} is snack", type: property, prop: snack}
  - {text: "{x} is a snack", type: property, prop: snack}
  - {text: "{x} is food", type: category, prop: food}
  - {text: "{x} is a condiment", type: property, prop: condiment}
  - {text: "{x} is red", type: property, prop: red}
  - {text: "{x} is a cup", type: property, prop: cup}
  - {text: "{x} is in category snacks", type: property, prop: snacks}
  - {text: "{x} belongs to snacks", type: category, prop: snacks}
  - {text: "{x} is of category food", type: property, prop: food}
  - {text: "{x} is a kind of snack", type: property, prop: snack}
  - {text: "{x} is one of the groceries", type: property, prop: groceries}
  - {text: "the glass is a cup", type: null, prop: cup, objects: [glass]}
  - {text: "the time is 9 am", type: time, at: "09:00"}
  - {text: "the time is 9:00", type: time, at: "09:00"}
  - {text: "it is 9 am", type: time, at: "09:00"}
  - {text: "time is 21:00", type: time, at: "21:00"}
  - {text: "the current time is 9 am", type: time, at: "09:00"}
  - {text: "it's 9 am", type: time, at: "09:00"}
  - {text: "the time is 9 o'clock", type: time, at: "09:00"}
  - {text: "current time is 09:00", type: time, at: "09:00"}
  - {text: "it is now 7:30 pm", type: null, at: "19:30"}
  - {text: "the clock says quarter past eight", type: time, at: "08:15"}
  - {text: "time == 9 am", type: time, at: "09:00"}
  - {text: "9 am", type: time, at: "09:00"}
unseen:
  - {text: "the pringles are in zone 1", type: location, objects: [pringles], place: zone 1}
  - {text: "the yellow bottle is on the right table", type: location, objects: [mustard], place: right table}
  - {text: "the blue bottle is in zone 2", type: zone, objects: [bottle], place: zone 2}
  - {text: "a cup is on the table on the right", type: location, objects: [glass], place: right table}
  - {text: "there is something in zone 2", type: location, objects: [], place: zone 2}
  - {text: "anything is on the bottom shelf", type: location, objects: [], place: bottom shelf}
  - {text: "the sponge is sitting in the dish area", type: location, objects: [sponge], place: dish area}
  - {text: "the glass remains in zone 2 for 15 seconds", type: location, objects: [glass], place: zone 2, seconds: 15}
  - {text: "the cheezit has been on the top shelf for two minutes", type: zone, objects: [cheezit], place: top shelf, seconds: 120}
  - {text: "the mustard stays on the right table for half a minute", type: location, objects: [mustard], place: right table, seconds: 30}
  - {text: "the dish area contains the sponge", type: location, objects: [sponge], place: dish area}
  - {text: "the top shelf has the cheezit on it", type: location, objects: [cheezit], place: top shelf}
  - {text: "a snack is on the table on the left", type: location, objects: [cheezit, pringles], place: left table}
  - {text: "the green can is in zone 1", type: location, objects: [pringles], place: zone 1}
  - {text: "{x} is a grocery", type: property, prop: grocery}
  - {text: "{x} is yellow", type: property, prop: yellow}
  - {text: "{x} is a bottle", type: category, prop: bottle}
  - {text: "{x} is snacks", type: property, prop: snacks}
  - {text: "{x} is in the food category", type: property, prop: food}
  - {text: "{x} belongs to the condiments", type: category, prop: condiments}
  - {text: "{x} is a type of food", type: property, prop: food}
  - {text: "the time is 7:15 am", type: time, at: "07:15"}
  - {text: "the time is now 6 pm", type: time, at: "18:00"}
  - {text: "it is noon", type: time, at: "12:00"}
  - {text: "it is midnight", type: time, at: "00:00"}
  - {text: "the time is half past seven", type: time, at: "07:30"}
  - {text: "time is 8:45", type: time, at: "08:45"}
  - {text: "the clock reads 10 pm", type: time, at: "22:00"}
  - {text: "it is 5 o'clock in the afternoon", type: time, at: "17:00"}
  - {text: "the time is 14:30", type: null, at: "14:30"}
