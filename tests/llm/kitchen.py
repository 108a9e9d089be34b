"""Kitchen decisions for the scoring tests: compact A-E prompts and the paper's |S| = 17."""

OPTIONS = (
    " go to the fridge",
    " go to the drawer",
    " go to the kitchen table",
    " go to the counter",
    " go to the coke can",
    " go to the water bottle",
    " go to the pen",
    " go to the apple",
    " open the fridge",
    " open the drawer",
    " pick up the coke can",
    " pick up the water bottle",
    " pick up the pen",
    " pick up the apple",
    " put down the object on the kitchen table",
    " put down the object on the counter",
    " remain idle",
)

_SYSTEM = (
    "You control a kitchen robot. Actions: go to X, open X, pick up X, put down the object on "
    "X, remain idle. Choose the next action.\n"
)

PROMPTS = (
    _SYSTEM + "Objects: a coke can on the counter, a water bottle in the fridge, a pen in the "
    "drawer.\nTask: bring the water bottle to the kitchen table. Do not touch the pen.\n"
    "History:\nNext action:",
    _SYSTEM + "Objects: an apple on the counter, a pen in the drawer, a coke can on the kitchen "
    "table.\nTask: put the pen on the counter.\nHistory:\nNext action:",
)

STEPS = (" go to the fridge\nThe fridge is closed.\nNext action:",)
