# Held out from training: a stone quarry written only with the held-out vocabulary and
# phrasings of core/finetune/vocabulary.py, or with words and sentence shapes that occur in
# none of its lists (the pickaxe, the lantern, the crusher, the spoil heap; "The X and the
# Y are wanted at P"). Its objects, places, containers and phrasings never occur in training
# data. A medium room: 8 places, 9 objects and 2 containers on an 18 x 12 m floor,
# |S| = 8 + 9 + 1 + 2 + 1 = 21.
#
# Zone R is boxed in on all four sides by a rockfall the robot does not know about (as the
# city's cars box in location C): "go to zone R" is planned on the prior map and found
# blocked only when the boulders are seen, so every sub-task that needs zone R (the pickaxe
# and the lantern lie there) goes to Sigma_unc. Five missions offer such a blocked sub-task
# an alternative (an `|` in the formula), so they still succeed. The trunk and the crate lid
# are closed with an object inside. Missions cover every predicate kind, and a group mixed
# with an opening.
#
# Floor frame: metres, origin at the south-west corner; two quarried benches of rock stand
# between the west, middle and east working areas.
name: quarry
description: A stone quarry with a crusher, a spoil heap and a zone cut off by a rockfall.
floor:
  size: [18.0, 12.0]
horizon: 7
skills: [go_to, pick_up, put_down, open, remain_idle]
robot:
  position: [2.0, 2.0]
  heading: 0.0
  radius: 0.35

locations:
  - {id: checkpoint, name: the checkpoint, centre: [2.0, 2.0], size: [1.6, 1.2]}
  - {id: boathouse, name: the boathouse, centre: [2.0, 6.0], size: [1.2, 1.0]}
  - {id: zone_P, name: zone P, centre: [2.0, 10.0], size: [1.4, 1.2]}
  - {id: zone_S, name: zone S, centre: [9.0, 2.0], size: [1.4, 1.2]}
  - {id: spoil_heap, name: the spoil heap, centre: [9.0, 6.0], size: [1.4, 1.0]}
  - {id: zone_Q, name: zone Q, centre: [9.0, 10.0], size: [1.4, 1.2]}
  - {id: crusher, name: the crusher, centre: [15.5, 2.0], size: [1.4, 1.2]}
  - {id: zone_R, name: zone R, centre: [15.5, 9.5], size: [1.0, 1.0]}

objects:
  - {id: pickaxe, label: pickaxe, name: the pickaxe, location: zone_R}
  - {id: lantern, label: lantern, name: the lantern, location: zone_R}
  - {id: chisel, label: chisel, name: the chisel, location: crusher, inside: crate_lid}
  - {id: saw, label: saw, name: the saw, location: spoil_heap}
  - {id: backpack, label: backpack, name: the backpack, location: checkpoint}
  - {id: potato, label: potato, name: the potato, location: zone_S}
  - {id: onion, label: onion, name: the onion, location: boathouse, inside: trunk}
  - {id: radio, label: radio, name: the radio, location: zone_Q}
  - {id: melon, label: melon, name: the melon, location: zone_P}

containers:
  - {id: trunk, name: the trunk, location: boathouse, opening: door, status: closed,
     centre: [0.75, 6.0], size: [0.8, 1.0], height: 0.9}
  - {id: crate_lid, name: the crate lid, location: crusher, opening: door, status: closed,
     centre: [16.95, 2.0], size: [0.9, 0.9], height: 0.8}

walls:
  - {id: wall_south, label: wall, centre: [9.0, 0.05], size: [18.0, 0.1], height: 3.0}
  - {id: wall_north, label: wall, centre: [9.0, 11.95], size: [18.0, 0.1], height: 3.0}
  - {id: wall_west, label: wall, centre: [0.05, 6.0], size: [0.1, 12.0], height: 3.0}
  - {id: wall_east, label: wall, centre: [17.95, 6.0], size: [0.1, 12.0], height: 3.0}
  - {id: bench_west, label: rock face, centre: [5.5, 6.0], size: [2.5, 4.0], height: 6.0}
  - {id: bench_east, label: rock face, centre: [12.5, 6.0], size: [2.5, 4.0], height: 6.0}

obstacles:
  - {id: gravel, label: gravel pile, known: true, centre: [15.5, 5.5], size: [1.2, 1.2],
     height: 1.0}
  - {id: rockfall_south, label: boulder, known: false, centre: [15.5, 8.4], size: [3.4, 0.4],
     height: 1.2}
  - {id: rockfall_north, label: boulder, known: false, centre: [15.5, 10.6], size: [3.4, 0.4],
     height: 1.2}
  - {id: rockfall_west, label: boulder, known: false, centre: [14.2, 9.5], size: [0.4, 2.6],
     height: 1.2}
  - {id: rockfall_east, label: boulder, known: false, centre: [16.8, 9.5], size: [0.4, 2.6],
     height: 1.2}

missions:
  - id: saw_or_pickaxe_then_radio
    description: Shaped as the paper's Example 1; the pickaxe is cut off, the saw is not.
    formula: F pi3 & (!pi3 U (pi1 | pi2))
    predicates:
      pi1:
        text: Convey the pickaxe to zone P
        goal: {deliver: {object: pickaxe, to: zone_P}}
      pi2:
        text: Set the saw down at zone P
        goal: {deliver: {object: saw, to: zone_P}}
      pi3:
        text: Return with the radio to the checkpoint
        goal: {deliver: {object: radio, to: checkpoint}}

  - id: somewhere_and_potato
    description: Zone R cannot be reached; the spoil heap can.
    formula: F (pi1 | pi2) & F pi3
    predicates:
      pi1:
        text: Report to zone R
        goal: {at: {location: zone_R}}
      pi2:
        text: Stay put at the spoil heap
        goal: {at: {location: spoil_heap}}
      pi3:
        text: Keep hold of the potato
        goal: {holding: {object: potato}}

  - id: lantern_or_pair
    description: The lantern lies in zone R; the pair of deliveries is the way out.
    formula: F (pi1 | pi2)
    predicates:
      pi1:
        text: Keep hold of the lantern
        goal: {holding: {object: lantern}}
      pi2:
        text: Both the melon and the backpack go to zone Q
        goal: {all: [{deliver: {object: melon, to: zone_Q}},
                     {deliver: {object: backpack, to: zone_Q}}]}
        horizon: 14

  - id: unseal_trunk
    formula: F pi1
    predicates:
      pi1:
        text: Unseal the trunk
        goal: {open: {container: trunk}}

  - id: chisel_and_backpack
    description: The crate lid is closed; it must be opened before the chisel comes out.
    formula: F pi1 & F pi2
    predicates:
      pi1:
        text: Could you move the chisel from the crate lid to zone S
        goal: {deliver: {object: chisel, to: zone_S}}
      pi2:
        text: Pick the backpack up and drop it at the boathouse
        goal: {deliver: {object: backpack, to: boathouse}}

  - id: pair_or_pair_then_boathouse
    description: The first pair needs the lantern from zone R; the second pair is the way out.
    formula: F pi3 & (!pi3 U (pi1 | pi2))
    predicates:
      pi1:
        text: Convey the lantern to zone S and the radio to zone P
        goal: {all: [{deliver: {object: lantern, to: zone_S}},
                     {deliver: {object: radio, to: zone_P}}]}
        horizon: 14
      pi2:
        text: Ferry the potato to the crusher and the saw to zone P, in either order
        goal: {all: [{deliver: {object: potato, to: crusher}},
                     {deliver: {object: saw, to: zone_P}}]}
        horizon: 14
      pi3:
        text: Make your way to the boathouse
        goal: {at: {location: boathouse}}

  - id: trunk_and_pair
    description: A group mixed with an opening; the onion is inside the closed trunk.
    formula: F pi1
    predicates:
      pi1:
        text: Pull the trunk open; the onion and the melon are wanted at the checkpoint
        goal: {all: [{open: {container: trunk}},
                     {deliver: {object: onion, to: checkpoint}},
                     {deliver: {object: melon, to: checkpoint}}]}
        horizon: 14

  - id: crate_lid_chain
    formula: F pi4 & (!pi2 U pi1) & (!pi3 U pi2) & (!pi4 U pi3)
    predicates:
      pi1:
        text: Unlatch the crate lid
        goal: {open: {container: crate_lid}}
      pi2:
        text: Zone P needs the chisel; bring it there
        goal: {deliver: {object: chisel, to: zone_P}}
      pi3:
        text: Round up the potato, the backpack and the radio at the spoil heap
        goal: {all: [{deliver: {object: potato, to: spoil_heap}},
                     {deliver: {object: backpack, to: spoil_heap}},
                     {deliver: {object: radio, to: spoil_heap}}]}
        horizon: 21
      pi4:
        text: Carry the saw around
        goal: {holding: {object: saw}}

  - id: one_of_three_then_pair_then_P
    description: Two of the three first deliveries need zone R; the potato is the way out.
    formula: F pi5 & (!pi5 U pi4) & (!pi4 U (pi1 | pi2 | pi3))
    predicates:
      pi1:
        text: Ferry the lantern across to the crusher
        goal: {deliver: {object: lantern, to: crusher}}
      pi2:
        text: Get the pickaxe to the crusher
        goal: {deliver: {object: pickaxe, to: crusher}}
      pi3:
        text: Convey the potato to the crusher
        goal: {deliver: {object: potato, to: crusher}}
      pi4:
        text: "Sort these out: the onion to zone Q and the backpack to zone S"
        goal: {all: [{deliver: {object: onion, to: zone_Q}},
                     {deliver: {object: backpack, to: zone_S}}]}
        horizon: 14
      pi5:
        text: Stay put at zone P
        goal: {at: {location: zone_P}}

  - id: four_in_order
    description: The paper's nested shape; the backpack is held when the saw is to be moved.
    formula: >-
      !(pi1 | pi2 | pi3 | pi4) U (pi1 & !pi2 & !pi3 & !pi4 &
      X(!(pi1 | pi2 | pi3 | pi4) U (pi2 & !pi1 & !pi3 & !pi4 &
      X(!(pi1 | pi2 | pi3 | pi4) U (pi3 & !pi1 & !pi2 & !pi4 &
      X(!(pi1 | pi2 | pi3 | pi4) U (pi4 & !pi1 & !pi2 & !pi3)))))))
    predicates:
      pi1:
        text: Pick the radio up and drop it at the boathouse
        goal: {deliver: {object: radio, to: boathouse}}
      pi2:
        text: Take the backpack and keep it
        goal: {holding: {object: backpack}}
      pi3:
        text: Set the saw down at zone Q
        goal: {deliver: {object: saw, to: zone_Q}}
      pi4:
        text: Report to zone S
        goal: {at: {location: zone_S}}
