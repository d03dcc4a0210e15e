# Regression values: natural frequencies of the built-in carbodies (studies/config/defaults/*.yaml).
# Provenance: computed by this code (see generated_by); the first vertical bending frequency of
# each Euler-Bernoulli body is also checked against its closed form in tests/test_golden.py, so
# this file guards the other modes and the exact numerics, not the physics alone.
# Regenerate deliberately with:  python tests/golden/regenerate.py   (then review the diff)
generated_by: carbody 0.1.0 at commit 8f8570a, python 3.11.7, 2026-12-16, python tests/golden/regenerate.py
tolerance_relative: 1.0e-09
bodies:
  khadanga:
    config: studies/config/defaults/khadanga.yaml
    modes:
    - label: 1st vertical bending
      frequency_hz: 8.502415863800467
    - label: 1st lateral bending
      frequency_hz: 14.10554014941943
    - label: 1st torsion
      frequency_hz: 19.811535987062427
    - label: 2nd vertical bending
      frequency_hz: 23.437237267840374
    - label: 2nd lateral bending
      frequency_hz: 38.88246547360889
    - label: 2nd torsion
      frequency_hz: 39.627960374812815
    - label: 1st axial
      frequency_hz: 44.29994120576348
    - label: 3rd vertical bending
      frequency_hz: 45.94635950123741
    - label: 3rd torsion
      frequency_hz: 59.45416276482385
    - label: 4th vertical bending
      frequency_hz: 75.95167955723562
    - label: 3rd lateral bending
      frequency_hz: 76.22518458724787
    - label: 4th torsion
      frequency_hz: 79.29503514482383
    - label: 2nd axial
      frequency_hz: 88.61081320775403
    - label: 5th torsion
      frequency_hz: 99.15547304254676
    - label: 5th vertical bending
      frequency_hz: 113.45874457701221
    - label: 6th torsion
      frequency_hz: 119.0403766321149
    - label: 4th lateral bending
      frequency_hz: 126.00412430513002
    - label: 3rd axial
      frequency_hz: 132.94354948748608
    - label: 7th torsion
      frequency_hz: 138.95465177648336
    - label: 6th vertical bending
      frequency_hz: 158.46726398016733
  khadanga_beam:
    config: studies/config/defaults/khadanga_beam.yaml
    modes:
    - label: 1st vertical bending
      frequency_hz: 8.502415863800467
    - label: 1st lateral bending
      frequency_hz: 14.10554014941943
    - label: 1st torsion
      frequency_hz: 19.811535987062427
    - label: 2nd vertical bending
      frequency_hz: 23.437237267840374
    - label: 2nd lateral bending
      frequency_hz: 38.88246547360889
    - label: 2nd torsion
      frequency_hz: 39.627960374812815
    - label: 1st axial
      frequency_hz: 44.29994120576348
    - label: 3rd vertical bending
      frequency_hz: 45.94635950123741
    - label: 3rd torsion
      frequency_hz: 59.45416276482385
    - label: 4th vertical bending
      frequency_hz: 75.95167955723562
    - label: 3rd lateral bending
      frequency_hz: 76.22518458724787
    - label: 4th torsion
      frequency_hz: 79.29503514482383
    - label: 2nd axial
      frequency_hz: 88.61081320775403
    - label: 5th torsion
      frequency_hz: 99.15547304254676
    - label: 5th vertical bending
      frequency_hz: 113.45874457701221
    - label: 6th torsion
      frequency_hz: 119.0403766321149
    - label: 4th lateral bending
      frequency_hz: 126.00412430513002
    - label: 3rd axial
      frequency_hz: 132.94354948748608
    - label: 7th torsion
      frequency_hz: 138.95465177648336
    - label: 6th vertical bending
      frequency_hz: 158.46726398016733
  khadanga_timoshenko:
    config: studies/config/defaults/khadanga_timoshenko.yaml
    modes:
    - label: 1st vertical bending
      frequency_hz: 7.881166691378869
    - label: 1st lateral bending
      frequency_hz: 12.69416372003084
    - label: 2nd vertical bending
      frequency_hz: 19.69055949003861
    - label: 1st torsion
      frequency_hz: 19.811535987062495
    - label: 2nd lateral bending
      frequency_hz: 29.98482774255039
    - label: 3rd vertical bending
      frequency_hz: 34.690039126000016
    - label: 2nd torsion
      frequency_hz: 39.62796037481284
    - label: 1st axial
      frequency_hz: 44.29994120576348
    - label: 3rd lateral bending
      frequency_hz: 50.151476861502424
    - label: 4th vertical bending
      frequency_hz: 51.45475019982026
    - label: 3rd torsion
      frequency_hz: 59.45416276482387
    - label: 5th vertical bending
      frequency_hz: 69.21830802941543
    - label: 4th lateral bending
      frequency_hz: 70.96115757092734
    - label: 4th torsion
      frequency_hz: 79.29503514482448
    - label: 6th vertical bending
      frequency_hz: 87.44617130035762
    - label: 2nd axial
      frequency_hz: 88.61081320775412
    - label: 5th lateral bending
      frequency_hz: 91.62305799468993
    - label: 5th torsion
      frequency_hz: 99.1554730425472
    - label: 7th vertical bending
      frequency_hz: 105.69310683908351
    - label: 6th lateral bending
      frequency_hz: 110.80371044905858
  wang2022:
    config: studies/config/defaults/wang2022.yaml
    modes:
    - label: 1st vertical bending
      frequency_hz: 12.300000042872092
    - label: 1st lateral bending
      frequency_hz: 18.88827921919163
    - label: 1st torsion
      frequency_hz: 19.69166803885416
    - label: 2nd vertical bending
      frequency_hz: 33.905424532356776
    - label: 2nd torsion
      frequency_hz: 39.38819490155507
    - label: 1st axial
      frequency_hz: 45.949569610384394
    - label: 2nd lateral bending
      frequency_hz: 52.06627020578024
    - label: 3rd torsion
      frequency_hz: 59.094440605578974
    - label: 3rd vertical bending
      frequency_hz: 66.46819361919647
    - label: 4th torsion
      frequency_hz: 78.81526754011453
    - label: 2nd axial
      frequency_hz: 91.91047705483503
    - label: 5th torsion
      frequency_hz: 98.55554161293547
    - label: 3rd lateral bending
      frequency_hz: 102.07071514076598
    - label: 4th vertical bending
      frequency_hz: 109.87531977119374
    - label: 6th torsion
      frequency_hz: 118.32013335009532
    - label: 3rd axial
      frequency_hz: 137.89406295267943
    - label: 7th torsion
      frequency_hz: 138.11391893205706
    - label: 8th torsion
      frequency_hz: 157.94178114930116
    - label: 5th vertical bending
      frequency_hz: 164.13482774729758
    - label: 4th lateral bending
      frequency_hz: 168.72810670463636
  wang2022_beam:
    config: studies/config/defaults/wang2022_beam.yaml
    modes:
    - label: 1st vertical bending
      frequency_hz: 12.300000042872092
    - label: 1st lateral bending
      frequency_hz: 18.88827921919163
    - label: 1st torsion
      frequency_hz: 19.69166803885416
    - label: 2nd vertical bending
      frequency_hz: 33.905424532356776
    - label: 2nd torsion
      frequency_hz: 39.38819490155507
    - label: 1st axial
      frequency_hz: 45.949569610384394
    - label: 2nd lateral bending
      frequency_hz: 52.06627020578024
    - label: 3rd torsion
      frequency_hz: 59.094440605578974
    - label: 3rd vertical bending
      frequency_hz: 66.46819361919647
    - label: 4th torsion
      frequency_hz: 78.81526754011453
    - label: 2nd axial
      frequency_hz: 91.91047705483503
    - label: 5th torsion
      frequency_hz: 98.55554161293547
    - label: 3rd lateral bending
      frequency_hz: 102.07071514076598
    - label: 4th vertical bending
      frequency_hz: 109.87531977119374
    - label: 6th torsion
      frequency_hz: 118.32013335009532
    - label: 3rd axial
      frequency_hz: 137.89406295267943
    - label: 7th torsion
      frequency_hz: 138.11391893205706
    - label: 8th torsion
      frequency_hz: 157.94178114930116
    - label: 5th vertical bending
      frequency_hz: 164.13482774729758
    - label: 4th lateral bending
      frequency_hz: 168.72810670463636
  wang2022_shell:
    config: studies/config/defaults/wang2022_shell.yaml
    modes:
    - label: 1st racking
      frequency_hz: 9.304432724554486
    - label: 1st vertical bending
      frequency_hz: 11.729449693597191
    - label: 1st lateral bending
      frequency_hz: 12.111836823187003
    - label: 1st breathing + local panel
      frequency_hz: 12.428493090067368
    - label: 2nd breathing + local panel
      frequency_hz: 13.000734406018738
    - label: 3rd breathing + local panel
      frequency_hz: 14.052342455889253
    - label: 1st torsion
      frequency_hz: 14.772628845239753
    - label: 4th breathing + local panel
      frequency_hz: 15.608839597669409
    - label: 2nd racking
      frequency_hz: 16.05536043254194
    - label: 5th breathing + local panel
      frequency_hz: 17.68736542904238
    - label: 2nd vertical bending
      frequency_hz: 19.46302061573926
    - label: 6th breathing + local panel
      frequency_hz: 20.250927928252132
    - label: 2nd lateral bending + local panel
      frequency_hz: 20.813987971080678
    - label: 1st local panel + lateral bending
      frequency_hz: 22.653536342526102
    - label: 7th breathing + local panel
      frequency_hz: 23.235767827382098
    - label: 3rd vertical bending + local panel
      frequency_hz: 23.55869211794594
    - label: 2nd local panel + lateral bending
      frequency_hz: 23.89906767739206
    - label: 3rd local panel + lateral bending
      frequency_hz: 25.19261946096118
    - label: 4th local panel + vertical bending
      frequency_hz: 25.422788110610604
    - label: 5th local panel
      frequency_hz: 25.995809837698424
    - label: 8th breathing + local panel
      frequency_hz: 26.629594466934705
    - label: 6th local panel + lateral bending
      frequency_hz: 26.83173437871787
    - label: 7th local panel + vertical bending
      frequency_hz: 27.214275699509116
    - label: 3rd racking
      frequency_hz: 27.538817602884745
    - label: 8th local panel
      frequency_hz: 28.32485108603542
    - label: 9th local panel + vertical bending
      frequency_hz: 28.68906857824717
    - label: 10th local panel + lateral bending
      frequency_hz: 29.088114991700753
    - label: 11th local panel + axial
      frequency_hz: 29.571605889242132
    - label: 9th breathing + local panel
      frequency_hz: 30.5523207306081
    - label: 2nd torsion
      frequency_hz: 30.96836464559838
