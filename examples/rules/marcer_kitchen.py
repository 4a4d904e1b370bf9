"""MARCER rule functions for the kitchen scene, one rule each, as a MARCER user writes them.

    marcer rules check examples/rules/marcer_kitchen.py --scene examples/scenes/kitchen.yaml
    marcer rules import examples/rules/marcer_kitchen.py --scene examples/scenes/kitchen.yaml

Each rule's trigger is inferred from its conditions (docs/DESIGN.md, "MARCER's rule API").
"""


# The example. Trigger: zone (a cup enters zone 2).
def tidy_cup(self):
    if self.check_condition('cup is in zone 2', type='location', function='tidy_cup'):
        self.pick('cup')
        self.place('table on the right')
    self.done()


# Properties only: no event to wait for, so MARCER's `none` (runs once, now).
def condiments_down(self):
    # MARCER's loop over the scene: every condiment goes to the bottom shelf
    for object in self.object_list:
        if self.check_condition(f'{object} is condiment', type='property',
                                function='condiments_down'):
            self.pick(object)
            self.place('the bottom shelf')
    return


# Trigger: zone_time (the sponge has stayed in the dish area for 8 s).
def sponge_dwell(self):
    """A zone + time rule: the sponge has stayed in the dish area for 8 seconds."""
    if self.check_condition('the sponge has been in the dish area for 8 seconds',
                            type='zone', function='sponge_dwell'):
        self.pick('sponge')
        self.place('the table on the left')
    self.done()


# Trigger: time (every day at 9:00); the location is checked when it fires.
def mustard_at_nine(self):
    if self.check_condition('the time is 9 am', type='time', function='mustard_at_nine') \
            and self.check_condition('mustard is on the table on the right', type='location',
                                     function='mustard_at_nine'):
        self.stack('mustard', 'bottom shelf')
