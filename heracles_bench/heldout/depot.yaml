# Held out from training: a riverside goods depot written only with the held-out vocabulary
# and phrasings of core/finetune/vocabulary.py, or with words and sentence shapes that occur
# in none of its lists (the crowbar, the ledger, the weighbridge, the mezzanine, the
# turnstile, the strongbox; "The X belongs at P", "Your next stop is P"). Its objects,
# places, containers and phrasings never occur in training data. It is larger than any
# training room (those have at most 12 places, 12 objects and 4 containers): 14 places,
# 14 objects and 4 containers on a 20 x 15 m floor, |S| = 14 + 14 + 1 + 4 + 1 = 34.
#
# Three containers are closed with objects inside (the trunk, the mailbox, the strongbox);
# the crate lid is open. The mailbox stands at the mailroom, which deliveries go to.
# Missions cover every predicate kind: single deliveries, groups of 2-4 deliveries to one
# place and to several (7 decisions per delivery), openings, being at a place, holding an
# object, and a group mixed with an opening.
#
# Floor frame: metres, origin at the south-west corner. Bays and the weighbridge along the
# south wall, the foyer to the checkpoint across the middle, the mailroom to the boathouse
# along the north wall; shelving racks stand between the rows.
name: depot
description: A riverside goods depot with four bays, a weighbridge, a mailroom and a boathouse.
floor:
  size: [20.0, 15.0]
horizon: 7
skills: [go_to, pick_up, put_down, open, remain_idle]
robot:
  position: [8.5, 6.0]
  heading: 1.5708
  radius: 0.3

locations:
  - {id: bay_P, name: bay P, centre: [2.5, 1.6], size: [1.2, 1.0]}
  - {id: bay_Q, name: bay Q, centre: [6.0, 1.6], size: [1.2, 1.0]}
  - {id: bay_R, name: bay R, centre: [9.5, 1.6], size: [1.2, 1.0]}
  - {id: bay_S, name: bay S, centre: [13.0, 1.6], size: [1.2, 1.0]}
  - {id: weighbridge, name: the weighbridge, centre: [17.5, 1.8], size: [2.4, 1.6]}
  - {id: foyer, name: the foyer, centre: [2.0, 7.5], size: [1.2, 1.0]}
  - {id: kiosk, name: the kiosk, centre: [6.5, 7.5], size: [1.2, 1.0]}
  - {id: turnstile, name: the turnstile, centre: [11.0, 7.5], size: [1.0, 1.0]}
  - {id: mezzanine, name: the mezzanine, centre: [15.5, 7.5], size: [1.2, 1.0]}
  - {id: checkpoint, name: the checkpoint, centre: [18.4, 7.5], size: [1.0, 1.0]}
  - {id: mailroom, name: the mailroom, centre: [2.5, 13.2], size: [1.2, 0.8]}
  - {id: archive, name: the archive, centre: [7.0, 13.2], size: [1.2, 0.8]}
  - {id: workshop, name: the workshop, centre: [11.5, 13.2], size: [1.2, 0.8]}
  - {id: boathouse, name: the boathouse, centre: [16.0, 13.2], size: [1.2, 0.8]}

objects:
  - {id: sandbag_1, label: sandbag, name: sandbag 1, location: boathouse, inside: trunk}
  - {id: sandbag_2, label: sandbag, name: sandbag 2, location: weighbridge}
  - {id: crowbar, label: crowbar, name: the crowbar, location: checkpoint, inside: crate_lid}
  - {id: ledger, label: ledger, name: the ledger, location: mailroom, inside: mailbox}
  - {id: trophy, label: trophy, name: the trophy, location: archive, inside: strongbox}
  - {id: globe, label: globe, name: the globe, location: archive, inside: strongbox}
  - {id: radio, label: radio, name: the radio, location: kiosk}
  - {id: tablet, label: tablet, name: the tablet, location: foyer}
  - {id: chisel, label: chisel, name: the chisel, location: workshop}
  - {id: saw, label: saw, name: the saw, location: workshop}
  - {id: toaster, label: toaster, name: the toaster, location: mezzanine}
  - {id: blender, label: blender, name: the blender, location: turnstile}
  - {id: thermos, label: thermos, name: the thermos, location: bay_R}
  - {id: teapot, label: teapot, name: the teapot, location: bay_S}

containers:
  - {id: trunk, name: the trunk, location: boathouse, opening: door, status: closed,
     centre: [16.0, 14.3], size: [1.2, 0.8], height: 0.9}
  - {id: mailbox, name: the mailbox, location: mailroom, opening: drawer, status: closed,
     centre: [2.5, 14.3], size: [1.0, 0.8], height: 1.2}
  - {id: strongbox, name: the strongbox, location: archive, opening: door, status: closed,
     centre: [7.0, 14.3], size: [1.0, 0.8], height: 1.4}
  - {id: crate_lid, name: the crate lid, location: checkpoint, opening: door, status: open,
     centre: [19.4, 7.5], size: [0.8, 0.9], height: 0.8}

walls:
  - {id: wall_south, label: wall, centre: [10.0, 0.05], size: [20.0, 0.1], height: 3.0}
  - {id: wall_north, label: wall, centre: [10.0, 14.95], size: [20.0, 0.1], height: 3.0}
  - {id: wall_west, label: wall, centre: [0.05, 7.5], size: [0.1, 15.0], height: 3.0}
  - {id: wall_east, label: wall, centre: [19.95, 7.5], size: [0.1, 15.0], height: 3.0}
  - {id: partition, label: wall, centre: [14.0, 10.4], size: [0.2, 2.6], height: 3.0}

furniture:
  - {id: rack_1, label: rack, centre: [4.2, 4.6], size: [3.0, 0.6], height: 2.2}
  - {id: rack_2, label: rack, centre: [11.2, 4.6], size: [3.0, 0.6], height: 2.2}
  - {id: rack_3, label: rack, centre: [4.2, 10.4], size: [3.0, 0.6], height: 2.2}
  - {id: rack_4, label: rack, centre: [9.8, 10.4], size: [3.0, 0.6], height: 2.2}
  - {id: kiosk_counter, label: counter, centre: [6.5, 8.4], size: [1.4, 0.5], height: 1.0}
  - {id: workshop_bench, label: bench, centre: [11.5, 14.3], size: [1.6, 0.7], height: 0.9}

missions:
  - id: toaster_to_Q
    formula: F pi1
    predicates:
      pi1:
        text: Convey the toaster to bay Q
        goal: {deliver: {object: toaster, to: bay_Q}}

  - id: trophy_to_kiosk
    description: The strongbox is closed; it must be opened first.
    formula: F pi1
    predicates:
      pi1:
        text: Could you move the trophy from the strongbox to the kiosk
        goal: {deliver: {object: trophy, to: kiosk}}

  - id: unseal_then_radio
    formula: F pi2 & (!pi2 U pi1)
    predicates:
      pi1:
        text: Unseal the trunk
        goal: {open: {container: trunk}}
      pi2:
        text: Return with the radio to the mailroom
        goal: {deliver: {object: radio, to: mailroom}}

  - id: tools_and_weighbridge
    formula: F pi1 & F pi2
    predicates:
      pi1:
        text: Both the chisel and the saw go to bay P
        goal: {all: [{deliver: {object: chisel, to: bay_P}},
                     {deliver: {object: saw, to: bay_P}}]}
        horizon: 14
      pi2:
        text: Report to the weighbridge
        goal: {at: {location: weighbridge}}

  - id: sort_three
    formula: F pi1
    predicates:
      pi1:
        text: >-
          Sort these out: the tablet to bay S, the blender to the archive and the thermos to the
          foyer
        goal: {all: [{deliver: {object: tablet, to: bay_S}},
                     {deliver: {object: blender, to: archive}},
                     {deliver: {object: thermos, to: foyer}}]}
        horizon: 21

  - id: crowbar_then_four
    description: The crowbar is still in hand when the four deliveries start.
    formula: F pi1 & (!pi1 U pi2)
    predicates:
      pi1:
        text: Round up the teapot, the toaster, sandbag 2 and the radio at the boathouse
        goal: {all: [{deliver: {object: teapot, to: boathouse}},
                     {deliver: {object: toaster, to: boathouse}},
                     {deliver: {object: sandbag_2, to: boathouse}},
                     {deliver: {object: radio, to: boathouse}}]}
        horizon: 28
      pi2:
        text: Keep hold of the crowbar
        goal: {holding: {object: crowbar}}

  - id: mailbox_and_pair
    description: A group mixed with an opening; the globe waits in the closed strongbox.
    formula: F pi1 & F pi2
    predicates:
      pi1:
        text: >-
          Unlatch the mailbox, and while you are about it ferry the globe to bay R and the saw
          to the turnstile
        goal: {all: [{open: {container: mailbox}},
                     {deliver: {object: globe, to: bay_R}},
                     {deliver: {object: saw, to: turnstile}}]}
        horizon: 14
      pi2:
        text: Stay put at the mezzanine
        goal: {at: {location: mezzanine}}

  - id: strongbox_chain
    formula: F pi1 & F pi2 & F pi3 & F pi4 & (!pi2 U pi1) & (!pi3 U pi2) & (!pi4 U pi3)
    predicates:
      pi1:
        text: Pull the strongbox open
        goal: {open: {container: strongbox}}
      pi2:
        text: Bay S needs the trophy; bring it there
        goal: {deliver: {object: trophy, to: bay_S}}
      pi3:
        text: Ferry the ledger across to the archive
        goal: {deliver: {object: ledger, to: archive}}
      pi4:
        text: Make your way to the turnstile
        goal: {at: {location: turnstile}}

  - id: four_in_order
    description: The paper's nested shape; the crowbar is held when the pair of deliveries starts.
    formula: >-
      !(pi1 | pi2 | pi3 | pi4) U (pi1 & !pi2 & !pi3 & !pi4 &
      X(!(pi1 | pi2 | pi3 | pi4) U (pi2 & !pi1 & !pi3 & !pi4 &
      X(!(pi1 | pi2 | pi3 | pi4) U (pi3 & !pi1 & !pi2 & !pi4 &
      X(!(pi1 | pi2 | pi3 | pi4) U (pi4 & !pi1 & !pi2 & !pi3)))))))
    predicates:
      pi1:
        text: Set sandbag 1 down at the mailroom
        goal: {deliver: {object: sandbag_1, to: mailroom}}
      pi2:
        text: Take the crowbar and keep it
        goal: {holding: {object: crowbar}}
      pi3:
        text: Ferry the teapot to bay P and the blender to the weighbridge, in either order
        goal: {all: [{deliver: {object: teapot, to: bay_P}},
                     {deliver: {object: blender, to: weighbridge}}]}
        horizon: 14
      pi4:
        text: Your next stop is the foyer
        goal: {at: {location: foyer}}

  - id: five_kinds
    formula: F pi2 & F pi4 & F pi5 & (!pi2 U pi1) & (!pi4 U pi3) & (!pi5 U pi4)
    predicates:
      pi1:
        text: Unseal the mailbox
        goal: {open: {container: mailbox}}
      pi2:
        text: Could you move the ledger from the mailbox to the weighbridge
        goal: {deliver: {object: ledger, to: weighbridge}}
      pi3:
        text: Convey the thermos and the tablet to the kiosk
        goal: {all: [{deliver: {object: thermos, to: kiosk}},
                     {deliver: {object: tablet, to: kiosk}}]}
        horizon: 14
      pi4:
        text: Carry the chisel around
        goal: {holding: {object: chisel}}
      pi5:
        text: Stay put at bay Q
        goal: {at: {location: bay_Q}}

  - id: blender_then_three
    formula: F pi1 & (!pi1 U pi2)
    predicates:
      pi1:
        text: Round up the globe, the trophy and the radio at bay R
        goal: {all: [{deliver: {object: globe, to: bay_R}},
                     {deliver: {object: trophy, to: bay_R}},
                     {deliver: {object: radio, to: bay_R}}]}
        horizon: 21
      pi2:
        text: The blender belongs at the mezzanine
        goal: {deliver: {object: blender, to: mezzanine}}

  - id: convey_four
    formula: F pi1
    predicates:
      pi1:
        text: >-
          Convey the teapot to the archive, sandbag 2 to bay P, the tablet to bay Q and the
          toaster to the workshop
        goal: {all: [{deliver: {object: teapot, to: archive}},
                     {deliver: {object: sandbag_2, to: bay_P}},
                     {deliver: {object: tablet, to: bay_Q}},
                     {deliver: {object: toaster, to: workshop}}]}
        horizon: 28
