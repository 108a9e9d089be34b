# Held out from training: a flooded district written only with the held-out vocabulary and
# phrasings of core/finetune/vocabulary.py. Zone R is boxed in by debris the robot does not
# know about (as the city's location C), so sub-tasks there are blocked and the planner must
# fall back on another. Layout as the city's: 5 places, 6 objects, no containers.
name: floodplain
description: A flooded district with sandbags, a checkpoint and a zone cut off by debris.
floor:
  size: [24.0, 18.0]
horizon: 7
skills: [go_to, pick_up, put_down, remain_idle]
robot:
  position: [4.0, 3.0]
  heading: 0.0
  radius: 0.4

locations:
  - {id: zone_P, name: zone P, centre: [4.0, 14.0], size: [2.0, 2.0]}
  - {id: zone_Q, name: zone Q, centre: [12.0, 14.0], size: [2.0, 2.0]}
  - {id: zone_R, name: zone R, centre: [20.0, 13.0], size: [2.0, 2.0]}
  - {id: zone_S, name: zone S, centre: [12.0, 3.0], size: [2.0, 2.0]}
  - {id: checkpoint, name: the checkpoint, centre: [4.0, 3.0], size: [2.0, 2.0]}

objects:
  - {id: sandbag_1, label: sandbag, name: sandbag 1, location: zone_R}
  - {id: sandbag_2, label: sandbag, name: sandbag 2, location: zone_R}
  - {id: sandbag_3, label: sandbag, name: sandbag 3, location: zone_Q}
  - {id: backpack, label: backpack, name: the backpack, location: zone_S}
  - {id: headset, label: headset, name: the headset, location: zone_S}
  - {id: boot, label: boot, name: the boot, location: checkpoint}

walls:
  - {id: block_west, label: building, centre: [8.0, 8.5], size: [4.0, 5.0], height: 12.0}
  - {id: block_east, label: building, centre: [16.0, 8.5], size: [4.0, 5.0], height: 9.0}

obstacles:
  - {id: silt, label: silt, known: true, centre: [20.0, 3.0], size: [1.5, 1.5], height: 0.8}
  - {id: debris_south, label: debris, known: false, centre: [20.0, 10.6], size: [4.5, 1.8],
     height: 1.5}
  - {id: debris_north, label: debris, known: false, centre: [20.0, 15.4], size: [4.5, 1.8],
     height: 1.5}
  - {id: debris_west, label: debris, known: false, centre: [17.6, 13.0], size: [1.8, 4.5],
     height: 1.5}
  - {id: debris_east, label: debris, known: false, centre: [22.4, 13.0], size: [1.8, 4.5],
     height: 1.5}

missions:
  - id: one_sandbag_then_backpack
    description: Shaped as the paper's Example 1; only sandbag 3 can be reached.
    formula: F pi4 & (!pi4 U (pi1 | pi2 | pi3))
    predicates:
      pi1:
        text: Convey sandbag 1 to zone P
        goal: {deliver: {object: sandbag_1, to: zone_P}}
      pi2:
        text: Ferry sandbag 2 across to zone P
        goal: {deliver: {object: sandbag_2, to: zone_P}}
      pi3:
        text: Set sandbag 3 down at zone P
        goal: {deliver: {object: sandbag_3, to: zone_P}}
      pi4:
        text: Zone Q needs the backpack; bring it there
        goal: {deliver: {object: backpack, to: zone_Q}}

  - id: headset_to_P
    formula: F pi1
    predicates:
      pi1:
        text: Get the headset to zone P
        goal: {deliver: {object: headset, to: zone_P}}

  - id: boot_before_headset
    formula: F pi1 & (!pi1 U pi2)
    predicates:
      pi1:
        text: Pick the headset up and drop it at zone Q
        goal: {deliver: {object: headset, to: zone_Q}}
      pi2:
        text: Return with the boot to zone S
        goal: {deliver: {object: boot, to: zone_S}}

  - id: three_in_a_chain
    formula: F pi1 & F pi2 & F pi3 & (!pi2 U pi1) & (!pi3 U pi2)
    predicates:
      pi1:
        text: Convey the backpack to the checkpoint
        goal: {deliver: {object: backpack, to: checkpoint}}
      pi2:
        text: Set sandbag 3 down at zone S
        goal: {deliver: {object: sandbag_3, to: zone_S}}
      pi3:
        text: Ferry the boot across to zone P
        goal: {deliver: {object: boot, to: zone_P}}
