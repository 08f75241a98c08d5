// The QLA build at its pins (qla_top_pins); paths relative to this file.
-F ../../../rtl/board.f
qla_top_pins.v
