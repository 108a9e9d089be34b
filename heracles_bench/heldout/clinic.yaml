# Held out from training: a small field clinic written only with the held-out vocabulary and
# phrasings of core/finetune/vocabulary.py, or with words and sentence shapes that occur in
# none of its lists (the stethoscope, the clipboard, the thermometer, the triage post, the
# autoclave, the incubator; "The X belongs at P"). Its objects, places, containers and
# phrasings never occur in training data. A medium room: 9 places, 9 objects and 3
# containers on an 11 x 8 m floor, |S| = 9 + 9 + 1 + 3 + 1 = 23.
#
# The autoclave and the mailbox are closed with an object inside; the incubator, at the
# pharmacy, is open. Missions cover every predicate kind: single deliveries, groups of 2-4
# deliveries to one place and to several (7 decisions per delivery), openings, being at a
# place, holding an object, and a group mixed with an opening.
#
# Floor frame: metres, origin at the south-west corner. The foyer, the triage post and the
# pharmacy along the south wall; the chapel, the autoclave, the mailbox and the balcony
# along the north wall, behind a partition with a way round at each end.
name: clinic
description: A field clinic with a triage post, a pharmacy, a chapel and a balcony.
floor:
  size: [11.0, 8.0]
horizon: 7
skills: [go_to, pick_up, put_down, open, remain_idle]
robot:
  position: [5.5, 3.5]
  heading: 1.5708
  radius: 0.3

locations:
  - {id: foyer, name: the foyer, centre: [1.5, 1.2], size: [1.2, 0.8]}
  - {id: triage_post, name: the triage post, centre: [5.5, 1.2], size: [1.2, 0.8]}
  - {id: pharmacy, name: the pharmacy, centre: [9.5, 1.4], size: [1.0, 1.0]}
  - {id: zone_Q, name: zone Q, centre: [1.5, 4.0], size: [1.0, 1.0]}
  - {id: zone_R, name: zone R, centre: [9.5, 4.0], size: [1.0, 1.0]}
  - {id: chapel, name: the chapel, centre: [1.6, 6.8], size: [1.2, 0.8]}
  - {id: by_autoclave, name: the autoclave, centre: [4.5, 6.8], size: [1.0, 0.7]}
  - {id: by_mailbox, name: the mailbox, centre: [7.0, 6.8], size: [1.0, 0.7]}
  - {id: balcony, name: the balcony, centre: [9.7, 6.8], size: [1.2, 0.8]}

objects:
  - {id: stethoscope, label: stethoscope, name: the stethoscope, location: triage_post}
  - {id: clipboard, label: clipboard, name: the clipboard, location: foyer}
  - {id: thermometer, label: thermometer, name: the thermometer, location: by_autoclave,
     inside: autoclave}
  - {id: headset, label: headset, name: the headset, location: chapel}
  - {id: binder, label: binder, name: the binder, location: by_mailbox, inside: mailbox}
  - {id: mitten_1, label: mitten, name: mitten 1, location: balcony}
  - {id: mitten_2, label: mitten, name: mitten 2, location: zone_R}
  - {id: kettle, label: kettle, name: the kettle, location: zone_Q}
  - {id: pear, label: pear, name: the pear, location: pharmacy, inside: incubator}

containers:
  - {id: autoclave, name: the autoclave, location: by_autoclave, opening: door, status: closed,
     centre: [4.5, 7.5], size: [0.8, 0.6], height: 1.0}
  - {id: mailbox, name: the mailbox, location: by_mailbox, opening: drawer, status: closed,
     centre: [7.0, 7.5], size: [0.8, 0.6], height: 0.9}
  - {id: incubator, name: the incubator, location: pharmacy, opening: door, status: open,
     centre: [10.45, 1.4], size: [0.7, 0.8], height: 1.3}

walls:
  - {id: wall_south, label: wall, centre: [5.5, 0.05], size: [11.0, 0.1], height: 2.5}
  - {id: wall_north, label: wall, centre: [5.5, 7.95], size: [11.0, 0.1], height: 2.5}
  - {id: wall_west, label: wall, centre: [0.05, 4.0], size: [0.1, 8.0], height: 2.5}
  - {id: wall_east, label: wall, centre: [10.95, 4.0], size: [0.1, 8.0], height: 2.5}
  - {id: partition, label: wall, centre: [5.5, 5.3], size: [5.0, 0.15], height: 2.5}

furniture:
  - {id: triage_table, label: table, centre: [5.5, 0.45], size: [1.4, 0.5], height: 0.8}
  - {id: pew, label: pew, centre: [1.6, 7.55], size: [1.6, 0.5], height: 0.5}
  - {id: railing, label: railing, centre: [9.7, 7.65], size: [1.6, 0.4], height: 1.0}

missions:
  - id: stethoscope_to_chapel
    formula: F pi1
    predicates:
      pi1:
        text: Set the stethoscope down at the chapel
        goal: {deliver: {object: stethoscope, to: chapel}}

  - id: pear_to_balcony
    description: The incubator is open; the pear can be taken out at once.
    formula: F pi1
    predicates:
      pi1:
        text: Could you move the pear from the incubator to the balcony
        goal: {deliver: {object: pear, to: balcony}}

  - id: unlatch_then_thermometer
    formula: F pi1 & (!pi1 U pi2)
    predicates:
      pi1:
        text: The thermometer belongs at zone Q
        goal: {deliver: {object: thermometer, to: zone_Q}}
      pi2:
        text: Unlatch the autoclave
        goal: {open: {container: autoclave}}

  - id: mittens_and_headset
    description: If the headset is held first, it must be put down before the mittens move.
    formula: F pi1 & F pi2
    predicates:
      pi1:
        text: Both mitten 1 and mitten 2 go to the foyer
        goal: {all: [{deliver: {object: mitten_1, to: foyer}},
                     {deliver: {object: mitten_2, to: foyer}}]}
        horizon: 14
      pi2:
        text: Keep hold of the headset
        goal: {holding: {object: headset}}

  - id: kettle_and_clipboard
    formula: F pi1
    predicates:
      pi1:
        text: Ferry the kettle to the triage post and the clipboard to the pharmacy, in either order
        goal: {all: [{deliver: {object: kettle, to: triage_post}},
                     {deliver: {object: clipboard, to: pharmacy}}]}
        horizon: 14

  - id: chapel_then_mailbox_pair
    description: A group mixed with an opening, after the robot has been to the chapel.
    formula: F pi1 & (!pi1 U pi2)
    predicates:
      pi1:
        text: >-
          Unseal the mailbox and sort these out as well: the binder to zone R and the
          stethoscope to the balcony
        goal: {all: [{open: {container: mailbox}},
                     {deliver: {object: binder, to: zone_R}},
                     {deliver: {object: stethoscope, to: balcony}}]}
        horizon: 14
      pi2:
        text: Report to the chapel
        goal: {at: {location: chapel}}

  - id: three_then_pharmacy
    formula: F pi2 & (!pi2 U pi1)
    predicates:
      pi1:
        text: Round up the headset, the kettle and the clipboard at the balcony
        goal: {all: [{deliver: {object: headset, to: balcony}},
                     {deliver: {object: kettle, to: balcony}},
                     {deliver: {object: clipboard, to: balcony}}]}
        horizon: 21
      pi2:
        text: Stay put at the pharmacy
        goal: {at: {location: pharmacy}}

  - id: autoclave_chain
    description: The pear is still in hand when mitten 1 is to be moved.
    formula: F pi4 & (!pi2 U pi1) & (!pi3 U pi2) & (!pi4 U pi3)
    predicates:
      pi1:
        text: Pull the autoclave open
        goal: {open: {container: autoclave}}
      pi2:
        text: Zone R needs the thermometer; bring it there
        goal: {deliver: {object: thermometer, to: zone_R}}
      pi3:
        text: Take the pear and keep it
        goal: {holding: {object: pear}}
      pi4:
        text: Return with mitten 1 to the chapel
        goal: {deliver: {object: mitten_1, to: chapel}}

  - id: four_in_order
    formula: >-
      !(pi1 | pi2 | pi3 | pi4) U (pi1 & !pi2 & !pi3 & !pi4 &
      X(!(pi1 | pi2 | pi3 | pi4) U (pi2 & !pi1 & !pi3 & !pi4 &
      X(!(pi1 | pi2 | pi3 | pi4) U (pi3 & !pi1 & !pi2 & !pi4 &
      X(!(pi1 | pi2 | pi3 | pi4) U (pi4 & !pi1 & !pi2 & !pi3)))))))
    predicates:
      pi1:
        text: Convey the headset to zone Q
        goal: {deliver: {object: headset, to: zone_Q}}
      pi2:
        text: >-
          Sort these out: the kettle to the chapel, the stethoscope to the foyer and mitten 2 to
          the pharmacy
        goal: {all: [{deliver: {object: kettle, to: chapel}},
                     {deliver: {object: stethoscope, to: foyer}},
                     {deliver: {object: mitten_2, to: pharmacy}}]}
        horizon: 21
      pi3:
        text: Carry the clipboard around
        goal: {holding: {object: clipboard}}
      pi4:
        text: Make your way to the balcony
        goal: {at: {location: balcony}}

  - id: mailbox_then_four
    formula: F pi1 & (!pi1 U pi2)
    predicates:
      pi1:
        text: Round up the binder, the thermometer, the pear and the kettle at the triage post
        goal: {all: [{deliver: {object: binder, to: triage_post}},
                     {deliver: {object: thermometer, to: triage_post}},
                     {deliver: {object: pear, to: triage_post}},
                     {deliver: {object: kettle, to: triage_post}}]}
        horizon: 28
      pi2:
        text: Unlatch the mailbox
        goal: {open: {container: mailbox}}
