# @package _global_
# profile=quick: a smoke run (conf/profile/quick.yaml); its numbers mean nothing.
tasks:
  light_bulb: {params: {n: 40}}
  hammer: {params: {n: 40}}
  cup: {params: {n: 40}}
