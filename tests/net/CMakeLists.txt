# SPDX-License-Identifier: MIT
# Tests for net.
