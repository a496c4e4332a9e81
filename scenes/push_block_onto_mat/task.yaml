# The blue toy brick (or the green arch block) pushed onto the woven mat or the felt coaster (its centre on the
# zone's top), riding up its 5 mm edge, never lifted.
family: push_to
relations: [on]
items: [block_blue, block_arch]
references: [mat_woven, coaster_felt]
