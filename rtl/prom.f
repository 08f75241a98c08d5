// File list of the M25P16 PROM interface (prom_if); paths relative to this file.
prom/prom_ram.v
prom/prom_if.v
