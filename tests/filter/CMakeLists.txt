# SPDX-License-Identifier: MIT
# Tests for filter.
