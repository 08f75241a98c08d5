// File list of one encoder channel (enc_channel); paths relative to this file.
+incdir+enc
enc/enc_channel.v
