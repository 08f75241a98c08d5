# SPDX-License-Identifier: MIT
# Tests for motion.
