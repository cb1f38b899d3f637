"""``python -m sb3_gcslnf.zoo``; the guard keeps ``--vec-env subproc`` workers, which import this module, from
running the command again (importing it registers the package's envs in them)."""

from sb3_gcslnf.zoo.launcher import main

if __name__ == "__main__":
    main()
