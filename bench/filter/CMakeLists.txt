# SPDX-License-Identifier: MIT
# Benchmarks for filter.
