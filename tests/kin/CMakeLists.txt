# SPDX-License-Identifier: MIT
# Tests for kin.
