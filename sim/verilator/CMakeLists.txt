# SPDX-License-Identifier: MIT
# Verilated firmware tops.
