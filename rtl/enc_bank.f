// File list of the encoder bank top (enc_bank); paths relative to this file.
-F enc_channel.f
enc/enc_timebase.v
enc/enc_bank.v
