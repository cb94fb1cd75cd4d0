# dataset4 of the drone recordings: 7 consumer cameras, detections in raw pixels, and the
# drone's RTK log on the timeline beside them.
cameras:
  - {name: gopro3,   detections: $CAMSYNC_DATA/dataset4/detections/cam0.txt, calibration: $CAMSYNC_DATA/calibration/gopro3/gopro3.json}
  - {name: p20pro,   detections: $CAMSYNC_DATA/dataset4/detections/cam1.txt, calibration: $CAMSYNC_DATA/calibration/p20pro/p20pro.json}
  - {name: mate7,    detections: $CAMSYNC_DATA/dataset4/detections/cam2.txt, calibration: $CAMSYNC_DATA/calibration/mate7/mate7.json}
  - {name: mate10,   detections: $CAMSYNC_DATA/dataset4/detections/cam3.txt, calibration: $CAMSYNC_DATA/calibration/mate10/mate10_2.json}
  - {name: sony5100, detections: $CAMSYNC_DATA/dataset4/detections/cam4.txt, calibration: $CAMSYNC_DATA/calibration/sony5100/sony5100.json}
  - {name: sonyG,    detections: $CAMSYNC_DATA/dataset4/detections/cam5.txt, calibration: $CAMSYNC_DATA/calibration/sonyG/sonyG_2.json}
  - {name: sony5n,   detections: $CAMSYNC_DATA/dataset4/detections/cam6.txt, calibration: $CAMSYNC_DATA/calibration/sony5n_1440x1080/sony5n_1440x1080.json}
  - {name: rtk,      trajectory: $CAMSYNC_DATA/dataset4/trajectory/rtk.txt}
