"""The clause shapes the command parser matches: declaratives, towers, pour, wipe, gestures,
stop (the verbs themselves are in `verbs.py`)."""

from __future__ import annotations

import re

DECLARE_LEAD = re.compile(
    r"^(?:(?:i|we) (?:would like|would love|want|need|wish|would prefer|prefer|expect)"
    r"(?: to (?:have|see|get|find))?|(?:my|our|the) (?:goal|aim|plan|wish|idea|task|job) is "
    r"(?:to (?:have|get|see|put|make|place|move)|that|for|having|getting)|make sure(?: that)?|"
    r"ensure(?: that)?|see to it that|check that|it would be (?:nice|great|good|lovely|"
    r"ideal|cool) (?:if|to have|to see)|i would be happy if|let us have|have|let|"
    r"can we have|can we get|could we have|could we get|i would like it if|"
    r"what (?:i|we) (?:want|need|would like) is(?: for| to have| to see)?)\s+(?P<rest>.+)$")
DECLARE_MODAL = re.compile(
    r"^(?P<a>.+?) (?:should|must|needs to|need to|has to|have to|ought to|is to|are to|"
    r"is supposed to|are supposed to|can|could|will|would|goes|go|belongs|belong|lives|live)"
    r"\s+(?P<b>.+)$")
COPULA = re.compile(r"\b(?:to be|be|is|are|were|was|sitting|standing|resting|lying|placed|"
                     r"put|set|located|positioned|ending up|end up|ends up|ended up|to go|go|"
                     r"goes|to sit|sit|sits|to stay|stay|stays|to rest|rest|rests|stand|"
                     r"stands|to end up|to end|moved|both|all)\s+(?=(?:on|in|at|to)\b)")
GERUNDS = {"putting": "put", "moving": "move", "placing": "place", "stacking": "stack",
            "taking": "take", "getting": "get", "picking": "pick", "grabbing": "grab",
            "setting": "set", "bringing": "bring", "wiping": "wipe", "pouring": "pour",
            "clearing": "clear", "building": "build", "waving": "wave", "shifting": "shift"}
TOWER_NOUN = (r"(?:one |a |an )?(?:tall |big |little |small |single )?"
              r"(?:(?:two|three|four|five|2|3|4|5) (?:block|piece|level|story|storey) )?"
              r"(?:tower|stack|pile|column)")
"""The noun phrase that names a tower ("a tall tower", "a four-block stack")."""
TOWER_HEAD = re.compile(rf"^(?:me |us )?{TOWER_NOUN}(?: out)?(?: of| with| from| using)?"
                        r"(?: the)?\s*(?P<list>.*)$")
POUR = re.compile(r"^(?:out )?(?:some |the |a little |a bit of |a drop of |all the |all )?"
                   r"(?:(?:water|liquid|juice|milk|coffee|tea|drink)s? )?(?:(?:from|out of) "
                   r"(?P<src>.+?) )?(?:in|on) (?P<dst>.+?)(?: (?:from|out of|using|with) "
                   r"(?P<src2>.+))?$")
POUR_OBJECT = re.compile(r"^(?:out )?(?P<src>.+?) (?:in|on) (?P<dst>.+)$")
FILL = re.compile(r"^(?:up )?(?P<dst>.+?)(?: (?:with|using) (?:some )?(?:water|liquid|juice|"
                   r"milk|coffee|tea|drink))?(?: (?:from|out of|using|with) (?P<src>.+))?$")
WIPE = re.compile(r"^(?:down |off |up )?(?P<surface>.+?)(?: (?:with|using) (?P<tool>.+))?$")
GIVE_WIPE = re.compile(r"^give (?P<surface>.+?) a (?:quick |good |little |proper )?"
                        r"(?:wipe|clean|scrub|wipe down|once over)(?: (?:with|using) "
                        r"(?P<tool>.+))?$")
USE_SPONGE = re.compile(r"^(?:use|take|grab) (?P<tool>(?:the |a )?sponge) (?:to|and) "
                         r"(?P<rest>.+)$")
READY = re.compile(r"^(?:(?:go|head|move|return|get|come|drive)(?: back| home)?(?: to)?|"
                    r"back to) (?:your |"
                    r"the |its )?(?:home|ready|start|starting|initial|rest|resting|neutral|"
                    r"default|original)(?: pose| position| configuration| spot| point| place)?"
                    r"$|^(?:go|head|come|get) back to where you (?:started|began|were)$")
WAVE = re.compile(r"^(?:wave|say (?:hi|hello|goodbye|bye)|greet|dance|"
                   r"give (?:me |us |them |everyone )?a (?:little |quick |friendly |big )?wave|"
                   r"do (?:a |the )?(?:little |quick |happy |small )?(?:dance|wave|jig))\b")
STOP = re.compile(r"^(?:(?:whoa|wait|hold on|no|hey)\s*,?\s*)*(?:stop|halt|freeze|abort|"
                   r"cancel that|cancel|hold it|stop stop)\b(?:\s*(?:it|that|now|moving|"
                   r"right there|right now|what you are doing|everything|immediately|"
                   r"the robot|,))*$")
