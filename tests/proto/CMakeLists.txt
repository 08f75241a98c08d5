# SPDX-License-Identifier: MIT
# Tests for proto.
