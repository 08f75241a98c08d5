# SPDX-License-Identifier: MIT
# petmoco-encdemo.
