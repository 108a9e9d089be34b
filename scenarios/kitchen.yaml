# The paper's numerical setup ("Comparative Numerical Experiments"): a kitchen with six
# objects, two of them inside containers whose status the robot learns only on arrival.
# Skills go to / pick up / put down / open / remain idle over 7 places, 6 objects and
# 2 containers give |S| = 7 + 6 + 1 + 2 + 1 = 17 decisions.
#
# Floor frame: metres, origin at the lower left corner of the room. Each location is the
# patch of floor the robot stands on to use the furniture or container next to it.
name: kitchen
description: A kitchen with a fridge, a drawer, a counter, a table, a shelf and two drop-off spots.
floor:
  size: [8.0, 6.0]
horizon: 7
skills: [go_to, pick_up, put_down, open, remain_idle]
robot:
  position: [2.5, 0.8]
  heading: 1.5708
  radius: 0.3

locations:
  - {id: counter, name: the counter, centre: [1.5, 4.6], size: [1.2, 0.8]}
  - {id: table, name: the table, centre: [4.0, 1.6], size: [1.2, 0.8]}
  - {id: shelf, name: the shelf, centre: [6.8, 4.7], size: [1.0, 0.8]}
  - {id: by_fridge, name: the fridge, centre: [4.0, 4.6], size: [1.0, 0.8]}
  - {id: by_drawer, name: the drawer, centre: [1.3, 2.5], size: [0.8, 1.0]}
  - {id: location_A, name: location A, centre: [6.5, 2.5], size: [1.0, 1.0]}
  - {id: location_B, name: location B, centre: [6.5, 0.9], size: [1.0, 1.0]}

objects:
  - {id: coke_1, label: Coke can, name: Coke can 1, location: counter}
  - {id: coke_2, label: Coke can, name: Coke can 2, location: table}
  - {id: water_bottle, label: water bottle, name: the water bottle, location: by_fridge,
     inside: fridge}
  - {id: pen, label: pen, name: the pen, location: by_drawer, inside: drawer}
  - {id: tin_can, label: tin can, name: the tin can, location: shelf}
  - {id: apple, label: apple, name: the apple, location: table}

containers:
  - {id: fridge, name: the fridge, location: by_fridge, opening: door, status: closed,
     centre: [4.0, 5.5], size: [0.8, 0.8], height: 1.8}
  - {id: drawer, name: the drawer, location: by_drawer, opening: drawer, status: closed,
     centre: [0.45, 2.5], size: [0.7, 1.0], height: 0.8}

walls:
  - {id: wall_south, label: wall, centre: [4.0, 0.05], size: [8.0, 0.1], height: 2.5}
  - {id: wall_north, label: wall, centre: [4.0, 5.95], size: [8.0, 0.1], height: 2.5}
  - {id: wall_west, label: wall, centre: [0.05, 3.0], size: [0.1, 6.0], height: 2.5}
  - {id: wall_east, label: wall, centre: [7.95, 3.0], size: [0.1, 6.0], height: 2.5}

furniture:
  - {id: counter_top, label: counter, centre: [1.5, 5.5], size: [2.0, 0.8], height: 0.9}
  - {id: dining_table, label: table, centre: [4.0, 2.5], size: [1.2, 0.8], height: 0.75}
  - {id: shelf_unit, label: shelf, centre: [6.8, 5.5], size: [1.4, 0.6], height: 1.2}

missions:
  - id: a_can_then_the_apple
    description: >-
      Medium; the paper's Example 1 in the kitchen: one of three objects to location B, then
      the apple to location A. Halting one leaves the others to try, so this is the default.
    formula: F pi4 & (!pi4 U (pi1 | pi2 | pi3))
    predicates:
      pi1:
        text: Deliver Coke can 1 to location B
        goal: {deliver: {object: coke_1, to: location_B}}
      pi2:
        text: Deliver the tin can to location B
        goal: {deliver: {object: tin_can, to: location_B}}
      pi3:
        text: Deliver the pen to location B
        goal: {deliver: {object: pen, to: location_B}}
      pi4:
        text: Deliver the apple to location A
        goal: {deliver: {to: location_A, object: apple}}

  - id: apple_to_A
    description: Easy; the paper's "Move object e to location x".
    formula: F pi1
    predicates:
      pi1:
        text: Deliver the apple to location A
        goal: {deliver: {object: apple, to: location_A}}

  - id: water_bottle_to_B
    description: Easy formula, but the fridge must be opened before the bottle can be taken.
    formula: F pi1
    predicates:
      pi1:
        text: Deliver the water bottle to location B
        goal: {deliver: {object: water_bottle, to: location_B}}

  - id: coke_before_apple
    description: Medium; the paper's Fig. 5 mission, Coke can 2 reaches A strictly before the apple.
    formula: F pi1 & (!pi1 U pi2)
    predicates:
      pi1:
        text: Deliver the apple to location A
        goal: {deliver: {object: apple, to: location_A}}
      pi2:
        text: Deliver Coke can 2 to location A
        goal: {deliver: {object: coke_2, to: location_A}}

  - id: open_fridge_before_pen
    description: Medium; open the fridge, and only then bring the pen out of the drawer.
    formula: F pi2 & (!pi2 U pi1)
    predicates:
      pi1:
        text: Open the fridge
        goal: {open: {container: fridge}}
      pi2:
        text: Deliver the pen to location B
        goal: {deliver: {object: pen, to: location_B}}

  - id: four_in_order
    description: Hard; four deliveries, each done once and exclusively, in this order.
    formula: >-
      !(pi1 | pi2 | pi3 | pi4) U (pi1 & !pi2 & !pi3 & !pi4 &
      X(!(pi1 | pi2 | pi3 | pi4) U (pi2 & !pi1 & !pi3 & !pi4 &
      X(!(pi1 | pi2 | pi3 | pi4) U (pi3 & !pi1 & !pi2 & !pi4 &
      X(!(pi1 | pi2 | pi3 | pi4) U (pi4 & !pi1 & !pi2 & !pi3)))))))
    predicates:
      pi1:
        text: Deliver Coke can 1 to location B
        goal: {deliver: {object: coke_1, to: location_B}}
      pi2:
        text: Deliver the pen to location A
        goal: {deliver: {object: pen, to: location_A}}
      pi3:
        text: Deliver the tin can to location B
        goal: {deliver: {object: tin_can, to: location_B}}
      pi4:
        text: Deliver the water bottle to the table
        goal: {deliver: {object: water_bottle, to: table}}
