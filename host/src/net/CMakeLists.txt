# SPDX-License-Identifier: MIT
# petmoco::net sources (added to petmoco_host).
