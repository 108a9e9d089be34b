# The paper's post-disaster city (Fig. 1, Example 1): four traffic cones, two fire hydrants,
# locations A-D, no containers. Skills go to / pick up / put down / remain idle over
# 5 places, 6 objects give |S| = 5 + 6 + 1 + 1 = 13 decisions. The fifth place is the
# depot the robot starts from (the paper does not name it; it makes |S| = 13).
#
# Cone 1 sits at location C, which parked cars box in on all four sides. The cars are
# unknown to the robot at the start: "go to location C" is planned on the prior map and
# found blocked only when the cars are seen. Cone 2 sits at location C as well, so it is
# unusable for the same, physical reason; this leaves cone 3 (at B) as the one cone that
# can be delivered, and Example 1's plan is the ground truth: go to B, pick up cone 3,
# go to A, put down, go to D, pick up fire hydrant 1, go to B, put down.
#
# Floor frame: metres, origin at the south-west corner; two city blocks stand between the
# streets.
name: city
description: A post-disaster city block with traffic cones, fire hydrants and blocked streets.
floor:
  size: [24.0, 18.0]
horizon: 7
skills: [go_to, pick_up, put_down, remain_idle]
robot:
  position: [4.0, 3.0]
  heading: 0.0
  radius: 0.4

locations:
  - {id: location_A, name: location A, centre: [4.0, 14.0], size: [2.0, 2.0]}
  - {id: location_B, name: location B, centre: [12.0, 14.0], size: [2.0, 2.0]}
  - {id: location_C, name: location C, centre: [20.0, 13.0], size: [2.0, 2.0]}
  - {id: location_D, name: location D, centre: [12.0, 3.0], size: [2.0, 2.0]}
  - {id: depot, name: the depot, centre: [4.0, 3.0], size: [2.0, 2.0]}

objects:
  - {id: cone_1, label: traffic cone, name: traffic cone 1, location: location_C}
  - {id: cone_2, label: traffic cone, name: traffic cone 2, location: location_C}
  - {id: cone_3, label: traffic cone, name: traffic cone 3, location: location_B}
  - {id: cone_4, label: traffic cone, name: traffic cone 4, location: location_D}
  - {id: hydrant_1, label: fire hydrant, name: fire hydrant 1, location: location_D}
  - {id: hydrant_2, label: fire hydrant, name: fire hydrant 2, location: depot}

walls:
  - {id: block_west, label: building, centre: [8.0, 8.5], size: [4.0, 5.0], height: 12.0}
  - {id: block_east, label: building, centre: [16.0, 8.5], size: [4.0, 5.0], height: 9.0}

obstacles:
  - {id: rubble, label: rubble, known: true, centre: [20.0, 3.0], size: [1.5, 1.5], height: 0.8}
  - {id: car_south, label: car, known: false, centre: [20.0, 10.6], size: [4.5, 1.8],
     height: 1.5}
  - {id: car_north, label: car, known: false, centre: [20.0, 15.4], size: [4.5, 1.8],
     height: 1.5}
  - {id: car_west, label: car, known: false, centre: [17.6, 13.0], size: [1.8, 4.5],
     height: 1.5}
  - {id: car_east, label: car, known: false, centre: [22.4, 13.0], size: [1.8, 4.5],
     height: 1.5}

missions:
  - id: example_1
    description: The paper's Example 1; a cone to A first, then the hydrant to B.
    formula: F pi4 & (!pi4 U (pi1 | pi2 | pi3))
    predicates:
      pi1:
        text: Deliver traffic cone 1 to location A
        goal: {deliver: {object: cone_1, to: location_A}}
      pi2:
        text: Deliver traffic cone 2 to location A
        goal: {deliver: {object: cone_2, to: location_A}}
      pi3:
        text: Deliver traffic cone 3 to location A
        goal: {deliver: {object: cone_3, to: location_A}}
      pi4:
        text: Deliver fire hydrant 1 to location B
        goal: {deliver: {object: hydrant_1, to: location_B}}

  - id: cone_4_to_A
    description: Easy; cone 4 waits at D next to the first hydrant.
    formula: F pi1
    predicates:
      pi1:
        text: Deliver traffic cone 4 to location A
        goal: {deliver: {object: cone_4, to: location_A}}

  - id: hydrant_before_cone
    description: Medium; fire hydrant 2 reaches location D strictly before cone 4 reaches B.
    formula: F pi1 & (!pi1 U pi2)
    predicates:
      pi1:
        text: Deliver traffic cone 4 to location B
        goal: {deliver: {object: cone_4, to: location_B}}
      pi2:
        text: Deliver fire hydrant 2 to location D
        goal: {deliver: {object: hydrant_2, to: location_D}}
