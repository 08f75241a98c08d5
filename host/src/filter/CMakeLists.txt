# SPDX-License-Identifier: MIT
# petmoco::filter sources (added to petmoco_host).
