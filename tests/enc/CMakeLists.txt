# SPDX-License-Identifier: MIT
# Tests for enc.
