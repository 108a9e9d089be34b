# Held out from training: a workshop annex written only with the held-out vocabulary and
# phrasings of core/finetune/vocabulary.py (its objects, places, containers and sentence
# shapes never occur in training data), to judge the adapted model on a room unlike the
# ones it was trained on. Layout as the kitchen's: 7 places, 6 objects, 2 containers.
name: workshop
description: A workshop annex with an oven, a mailbox, an archive, a kiosk and two bays.
floor:
  size: [8.0, 6.0]
horizon: 7
skills: [go_to, pick_up, put_down, open, remain_idle]
robot:
  position: [2.5, 0.8]
  heading: 1.5708
  radius: 0.3

locations:
  - {id: archive, name: the archive, centre: [1.5, 4.6], size: [1.2, 0.8]}
  - {id: kiosk, name: the kiosk, centre: [4.0, 1.6], size: [1.2, 0.8]}
  - {id: cellar, name: the cellar, centre: [6.8, 4.7], size: [1.0, 0.8]}
  - {id: by_oven, name: the oven, centre: [4.0, 4.6], size: [1.0, 0.8]}
  - {id: by_mailbox, name: the mailbox, centre: [1.3, 2.5], size: [0.8, 1.0]}
  - {id: bay_P, name: bay P, centre: [6.5, 2.5], size: [1.0, 1.0]}
  - {id: bay_Q, name: bay Q, centre: [6.5, 0.9], size: [1.0, 1.0]}

objects:
  - {id: kettle, label: kettle, name: the kettle, location: archive}
  - {id: thermos, label: thermos, name: the thermos, location: kiosk}
  - {id: ladle, label: ladle, name: the ladle, location: by_oven, inside: oven}
  - {id: pliers, label: pliers, name: the pliers, location: by_mailbox, inside: mailbox}
  - {id: radio, label: radio, name: the radio, location: cellar}
  - {id: pear, label: pear, name: the pear, location: kiosk}

containers:
  - {id: oven, name: the oven, location: by_oven, opening: door, status: closed,
     centre: [4.0, 5.5], size: [0.8, 0.8], height: 1.8}
  - {id: mailbox, name: the mailbox, location: by_mailbox, opening: drawer, status: closed,
     centre: [0.45, 2.5], size: [0.7, 1.0], height: 0.8}

walls:
  - {id: wall_south, label: wall, centre: [4.0, 0.05], size: [8.0, 0.1], height: 2.5}
  - {id: wall_north, label: wall, centre: [4.0, 5.95], size: [8.0, 0.1], height: 2.5}
  - {id: wall_west, label: wall, centre: [0.05, 3.0], size: [0.1, 6.0], height: 2.5}
  - {id: wall_east, label: wall, centre: [7.95, 3.0], size: [0.1, 6.0], height: 2.5}

furniture:
  - {id: archive_shelf, label: shelf, centre: [1.5, 5.5], size: [2.0, 0.8], height: 0.9}
  - {id: kiosk_desk, label: desk, centre: [4.0, 2.5], size: [1.2, 0.8], height: 0.75}
  - {id: cellar_rack, label: rack, centre: [6.8, 5.5], size: [1.4, 0.6], height: 1.2}

missions:
  - id: pear_to_P
    formula: F pi1
    predicates:
      pi1:
        text: Convey the pear to bay P
        goal: {deliver: {object: pear, to: bay_P}}

  - id: pliers_to_Q
    description: The mailbox is closed; it must be opened first.
    formula: F pi1
    predicates:
      pi1:
        text: Could you move the pliers from the mailbox to bay Q
        goal: {deliver: {object: pliers, to: bay_Q}}

  - id: thermos_before_kettle
    formula: F pi1 & (!pi1 U pi2)
    predicates:
      pi1:
        text: Set the kettle down at bay P
        goal: {deliver: {object: kettle, to: bay_P}}
      pi2:
        text: Ferry the thermos across to bay P
        goal: {deliver: {object: thermos, to: bay_P}}

  - id: radio_and_ladle
    formula: F pi1 & F pi2
    predicates:
      pi1:
        text: Get the radio to the kiosk
        goal: {deliver: {object: radio, to: kiosk}}
      pi2:
        text: Pick the ladle up and drop it at bay Q
        goal: {deliver: {object: ladle, to: bay_Q}}

  - id: unlatch_then_pear
    formula: F pi2 & (!pi2 U pi1)
    predicates:
      pi1:
        text: Unlatch the oven
        goal: {open: {container: oven}}
      pi2:
        text: Return with the pear to the archive
        goal: {deliver: {object: pear, to: archive}}

  - id: one_of_three_then_radio
    description: Shaped as the paper's Example 1; any one of three, then the radio.
    formula: F pi4 & (!pi4 U (pi1 | pi2 | pi3))
    predicates:
      pi1:
        text: Convey the thermos to bay Q
        goal: {deliver: {object: thermos, to: bay_Q}}
      pi2:
        text: Set the pear down at bay Q
        goal: {deliver: {object: pear, to: bay_Q}}
      pi3:
        text: Ferry the kettle across to bay Q
        goal: {deliver: {object: kettle, to: bay_Q}}
      pi4:
        text: Bay P needs the radio; bring it there
        goal: {deliver: {object: radio, to: bay_P}}

  - id: four_in_order
    formula: >-
      !(pi1 | pi2 | pi3 | pi4) U (pi1 & !pi2 & !pi3 & !pi4 &
      X(!(pi1 | pi2 | pi3 | pi4) U (pi2 & !pi1 & !pi3 & !pi4 &
      X(!(pi1 | pi2 | pi3 | pi4) U (pi3 & !pi1 & !pi2 & !pi4 &
      X(!(pi1 | pi2 | pi3 | pi4) U (pi4 & !pi1 & !pi2 & !pi3)))))))
    predicates:
      pi1:
        text: Get the kettle to bay Q
        goal: {deliver: {object: kettle, to: bay_Q}}
      pi2:
        text: Could you move the ladle from the oven to bay P
        goal: {deliver: {object: ladle, to: bay_P}}
      pi3:
        text: Pick the radio up and drop it at the kiosk
        goal: {deliver: {object: radio, to: kiosk}}
      pi4:
        text: Convey the thermos to the archive
        goal: {deliver: {object: thermos, to: archive}}
