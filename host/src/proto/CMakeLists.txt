# SPDX-License-Identifier: MIT
# petmoco::proto sources (added to petmoco_host).
