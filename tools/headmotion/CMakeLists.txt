# SPDX-License-Identifier: MIT
# petmoco-headmotion.
