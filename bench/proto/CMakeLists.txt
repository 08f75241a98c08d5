# SPDX-License-Identifier: MIT
# Benchmarks for proto.
