# SPDX-License-Identifier: MIT
# Benchmarks for enc.
