; MARCER tabletop domain: the 4-operator blocks world generalised to many surfaces.
; Objects rest either on another object (on) or directly at a slot (at): a free spot of a
; table, shelf board, area or zone, computed from the scene graph. Only `stackable`
; objects (blocks, boxes, cylinders) carry others; cups, bottles and sponges are `item`s.
; Every action has arity 2 so that grounding stays fast with 50+ objects.
(define (domain tabletop)
  (:requirements :strips :typing :negative-preconditions)
  (:types
    thing slot - object
    stackable item - thing)
  (:predicates
    (on ?x - thing ?y - stackable)     ; x rests directly on y
    (at ?x - thing ?s - slot)          ; x rests directly at slot s
    (clear ?x - thing)                 ; nothing rests on x, and x is not held
    (free ?s - slot)                   ; nothing rests at s
    (fits ?x - thing ?s - slot)        ; static: x's footprint fits at s
    (can-stack ?x - thing ?y - stackable) ; static: x may be put on y
    (holding ?x - thing)
    (handempty))

  (:action pick-up
    :parameters (?x - thing ?s - slot)
    :precondition (and (at ?x ?s) (clear ?x) (handempty))
    :effect (and (holding ?x) (free ?s)
                 (not (at ?x ?s)) (not (clear ?x)) (not (handempty))))

  (:action put-down
    :parameters (?x - thing ?s - slot)
    :precondition (and (holding ?x) (free ?s) (fits ?x ?s))
    :effect (and (at ?x ?s) (clear ?x) (handempty)
                 (not (holding ?x)) (not (free ?s))))

  (:action unstack
    :parameters (?x - thing ?y - stackable)
    :precondition (and (on ?x ?y) (clear ?x) (handempty))
    :effect (and (holding ?x) (clear ?y)
                 (not (on ?x ?y)) (not (clear ?x)) (not (handempty))))

  (:action stack
    :parameters (?x - thing ?y - stackable)
    :precondition (and (holding ?x) (clear ?y) (can-stack ?x ?y))
    :effect (and (on ?x ?y) (clear ?x) (handempty)
                 (not (holding ?x)) (not (clear ?y)))))
