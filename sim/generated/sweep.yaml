# The generated set as a sweep (`godhs-bt sweep generated`): the four strategies over the 200
# searches of the 50 generated homes beside this file, as `godhs-bt bench search --set generated`.
trees: [godhs, coverage, random, nearest]
targets: targets.yaml
