#!/usr/bin/env bash
# Figs. 12 and 13: the grid of grid.sh for L/H = 2 at P_ext = 0.003.
#   studies/paper/grid_L2.sh
export L=2 NAME=grid_L2 PEXTS=0.003
exec "$(dirname "$0")/grid.sh"
