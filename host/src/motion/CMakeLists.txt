# SPDX-License-Identifier: MIT
# petmoco::motion sources (added to petmoco_host).
