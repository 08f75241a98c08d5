// The channel-level test top (enc_channel_top); paths relative to this file.
-F ../../../rtl/enc_channel.f
../../../rtl/enc/enc_timebase.v
enc_channel_top.v
