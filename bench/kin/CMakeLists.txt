# SPDX-License-Identifier: MIT
# Benchmarks for kin.
