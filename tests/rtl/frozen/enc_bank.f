// The frozen encoder bank (enc_bank) of tests/rtl/frozen; paths relative to this file.
enc/enc_input_filter.v
enc/enc_quadrature.v
enc/enc_index.v
enc/enc_period.v
enc/enc_channel.v
enc/enc_bank.v
