# SPDX-License-Identifier: MIT
# Tests for model.
