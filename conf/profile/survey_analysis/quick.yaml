# @package _global_
survey:
  participants: 4
